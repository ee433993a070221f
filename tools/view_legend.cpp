#include "view_legend.hpp"

#include <algorithm>
#include <sstream>

#include "tools/image_io.hpp"
#include "tools/oiio_loader.hpp"

namespace softvs::cli {
namespace {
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
    strip.label(x0, kBaseline, text, kTextSize, ink);

    // The view's rows, then the strip's: the same format, the same width.
    RenderTarget out(w, h + kLegendHeight, view.format(), false);
    auto copy_rows = [&](const RenderTarget& from, int to_row) {
        const std::size_t row = std::size_t(w) * 4;
        for (int y = 0; y < from.height(); ++y) {
            if (from.format() == ColorFormat::rgba32f)
                std::copy_n(from.color_f32().data() + y * row, row, out.color_f32_row(to_row + y));
            else
                std::copy_n(from.color_u8().data() + y * row, row, out.color_u8_row(to_row + y));
        }
    };
    copy_rows(view, 0);
    copy_rows(strip.target(view.format()), h);
    return out;
}

}  // namespace softvs::cli
