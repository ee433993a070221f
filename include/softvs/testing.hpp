// testing.hpp — GoogleTest assertions for images (CMake target softvs::testing).
//
//     EXPECT_IMAGE_NEAR(image, "tests/golden/highlight.png", 1.0 / 255);
//     EXPECT_PIXEL_NEAR(image, 32, 24, softvs::hlsl::float4(1, 1, 1, 1), 1.0 / 255);
//     EXPECT_REGIONS_NEAR(image, left, right, softvs::testing::Flip::horizontal, 1.0 / 255);
//
// Tolerances are the largest difference allowed in any channel, in [0, 1] units (1/255 is one
// 8-bit step). On a failure, the actual image, the expected one and their difference are written
// side by side into the output directory (SOFTVS_TEST_OUTPUT, default ./softvs-test-output) and
// their paths and the worst pixels are printed. With SOFTVS_UPDATE_GOLDEN=1 in the environment the
// golden is rewritten from the actual image instead (review it by eye before committing it).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "softvs.hpp"

namespace softvs::testing {

struct PixelDifference {
    int x = 0, y = 0;
    hlsl::float4 actual{0}, expected{0};
    double difference = 0;  // the largest channel difference
};

// What comparing an image with a golden file found.
struct ImageComparison {
    bool passed = false;
    bool updated = false;  // SOFTVS_UPDATE_GOLDEN rewrote the golden
    double max_difference = 0, rmse = 0;
    long pixels_over = 0;                // pixels with a channel difference above the tolerance
    std::vector<PixelDifference> worst;  // up to 5, worst first
    std::filesystem::path actual, expected, difference;  // written when it failed
    std::string message;                                 // what a failed assertion prints
};

ImageComparison compare_with_golden(const Image& image, const std::filesystem::path& golden,
                                    double tolerance);

// A rectangle of pixels, and how the second region of EXPECT_REGIONS_NEAR is read.
struct Region {
    int x = 0, y = 0, width = 0, height = 0;
};
enum class Flip { none, horizontal, vertical };

// The predicate formatters behind the macros.
::testing::AssertionResult ImageNear(const char*, const char*, const char*, const Image& image,
                                     const std::filesystem::path& golden, double tolerance);
::testing::AssertionResult PixelNear(const char*, const char*, const char*, const char*, const char*,
                                     const Image& image, int x, int y, const hlsl::float4& expected,
                                     double tolerance);
::testing::AssertionResult RegionsNear(const char*, const char*, const char*, const char*, const char*,
                                       const Image& image, const Region& a, const Region& b, Flip flip,
                                       double tolerance);

}  // namespace softvs::testing

#define EXPECT_IMAGE_NEAR(image, golden, tolerance) \
    EXPECT_PRED_FORMAT3(::softvs::testing::ImageNear, image, golden, tolerance)
#define ASSERT_IMAGE_NEAR(image, golden, tolerance) \
    ASSERT_PRED_FORMAT3(::softvs::testing::ImageNear, image, golden, tolerance)
#define EXPECT_PIXEL_NEAR(image, x, y, rgba, tolerance) \
    EXPECT_PRED_FORMAT5(::softvs::testing::PixelNear, image, x, y, rgba, tolerance)
#define ASSERT_PIXEL_NEAR(image, x, y, rgba, tolerance) \
    ASSERT_PRED_FORMAT5(::softvs::testing::PixelNear, image, x, y, rgba, tolerance)
#define EXPECT_REGIONS_NEAR(image, a, b, flip, tolerance) \
    EXPECT_PRED_FORMAT5(::softvs::testing::RegionsNear, image, a, b, flip, tolerance)
#define ASSERT_REGIONS_NEAR(image, a, b, flip, tolerance) \
    ASSERT_PRED_FORMAT5(::softvs::testing::RegionsNear, image, a, b, flip, tolerance)
