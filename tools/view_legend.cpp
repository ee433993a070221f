#include "view_legend.hpp"

#include <algorithm>
#include <sstream>

#include "tools/image_io.hpp"
#include "tools/oiio_loader.hpp"

namespace softvs::cli {
namespace {
const std::string kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // Debian fonts-dejavu-core
const std::string kPurpose = "the view's legend";
constexpr int kMargin = 8, kRampTop = 4, kRampBottom = 14, kBaseline = 30, kTextSize = 12;

std::string number(double v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
}
}  // namespace

RenderTarget with_legend(const RenderTarget& view, const scenes::ViewScale& scale) {
    const int w = view.width(), h = view.height();
    const float background[3] = {0.1f, 0.1f, 0.1f}, ink[3] = {0.95f, 0.95f, 0.95f};
    oiio::Canvas strip(w, kLegendHeight, background, kPurpose);
    const int x0 = std::min(kMargin, w - 1), x1 = std::max(x0, w - 1 - kMargin);
    for (int x = x0; x <= x1; ++x) {
        const hlsl::float3 c = scale.color(x1 > x0 ? double(x - x0) / (x1 - x0) : 0.0);
        const float rgb[3] = {c.r, c.g, c.b};
        strip.box(x, kRampTop, x, kRampBottom, rgb, true);
    }
    const std::string text = number(scale.low) + " .. " + number(scale.high) + ": " + scale.quantity;
    if (const std::string error = strip.text(x0, kBaseline, text, kTextSize, kFont, ink); !error.empty())
        throw ImageError(kPurpose + ": cannot write it with " + kFont + ": " + error +
                         " (install fonts-dejavu-core)");

    RenderTarget out(w, h + kLegendHeight, view.format(), false);
    const std::size_t row_floats = std::size_t(w) * 4;
    for (int y = 0; y < h; ++y) {
        if (view.format() == ColorFormat::rgba32f)
            std::copy_n(view.color_f32().data() + y * row_floats, row_floats, out.color_f32_row(y));
        else
            std::copy_n(view.color_u8().data() + y * row_floats, row_floats, out.color_u8_row(y));
    }
    const std::vector<float> rgb = strip.pixels();
    for (int y = 0; y < kLegendHeight; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c) {
                const float v = c < 3 ? rgb[(std::size_t(y) * w + x) * 3 + c] : 1.0f;
                if (out.format() == ColorFormat::rgba32f)
                    out.color_f32_row(h + y)[4 * x + c] = v;
                else
                    out.color_u8_row(h + y)[4 * x + c] = to_unorm8(v);
            }
    return out;
}

}  // namespace softvs::cli
