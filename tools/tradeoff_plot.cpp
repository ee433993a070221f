// The trade-off plot: the study's figures drawn into a RenderTarget with OpenImageIO (through
// softvs's module, oiio_loader.hpp: the text's size is measured there too). The layout
// (scales, points, label boxes) is computed first, apart from the drawing, so that it can be tested.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "tools/image_io.hpp"
#include "tools/oiio_loader.hpp"
#include "tradeoff.hpp"

namespace softvs::tradeoff {
namespace {

const std::string kPurpose = "the trade-off plot";
constexpr int kWidth = 1100, kLeft = 90, kRight = 260;  // margins: tick labels left, the key right
constexpr int kPanelHeight = 400, kErrorTop = 70, kChangeTop = 570;
constexpr int kLabelSize = 13, kKeyPitch = 20, kMarker = 4;  // marker: a (2 kMarker + 1) px square
constexpr double kErrorFloor = 1e-6;  // a zero error (never seen: the reference is unlike them all)

std::string sci(double v) {
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
}

// A text's ink box (w, h) and where its origin (baseline left) lies from the box's top-left.
struct TextExtent {
    int w = 0, h = 0, dx = 0, dy = 0;
};
TextExtent measure(const std::string& text, int size) {
    const auto r = oiio::text_size(text, size, oiio::kLabelFont, kPurpose);  // {xbegin, xend, ybegin, yend}
    if (!r)  // no font: an estimate, enough for a layout (drawing will fail and say why)
        return {int(std::ceil(0.65 * size * double(text.size()))), size, 0, int(0.8 * size)};
    return {(*r)[1] - (*r)[0], (*r)[3] - (*r)[2], -(*r)[0], -(*r)[2]};
}

Box marker_box(int x, int y) { return {x - kMarker, y - kMarker, x + kMarker + 1, y + kMarker + 1}; }

// The box's pixel nearest to a point, and the distance from the point to the box (0 inside).
std::pair<int, int> nearest_in(const Box& b, int x, int y) {
    return {std::clamp(x, b.x0, b.x1 - 1), std::clamp(y, b.y0, b.y1 - 1)};
}
double distance(const Box& b, int x, int y) {
    const auto [nx, ny] = nearest_in(b, x, y);
    return std::hypot(double(nx - x), double(ny - y));
}

// Pixel positions on a log axis: [log_min, log_max] onto [from, to] (to < from: y grows down).
int log_pos(double v, double log_min, double log_max, int from, int to) {
    return from + int(std::lround((std::log10(v) - log_min) / (log_max - log_min) * (to - from)));
}

// Time on x, shared by both panels: whole decades around the data.
struct TimeAxis {
    double log_min = -1, log_max = 2;
    int x(double ms) const { return log_pos(std::max(ms, 1e-3), log_min, log_max, kLeft, kWidth - kRight); }
};
TimeAxis time_axis(const Study& s) {
    double lo = 1e30, hi = 0;
    for (const Row& r : s.rows) lo = std::min(lo, r.median_ms), hi = std::max(hi, r.median_ms);
    if (s.rows.empty()) lo = hi = 1;
    TimeAxis a;
    a.log_min = std::floor(std::log10(std::max(lo, 1e-3)));
    a.log_max = std::max(a.log_min + 1, std::ceil(std::log10(std::max(hi, 1e-3)) + 1e-9));
    return a;
}

int panel_y(const Panel& p, double v) { return log_pos(v, p.log_min, p.log_max, p.frame.y1, p.frame.y0); }

// The Pareto front of the error panel: rows no other row beats on time and error, one of them strictly.
std::vector<bool> pareto_front(const Study& s) {
    std::vector<bool> front(s.rows.size());
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        bool dominated = false;
        for (std::size_t j = 0; j < s.rows.size() && !dominated; ++j) {
            const Row &a = s.rows[j], &b = s.rows[i];
            dominated = j != i && a.median_ms <= b.median_ms && a.error.rmse <= b.error.rmse &&
                        (a.median_ms < b.median_ms || a.error.rmse < b.error.rmse);
        }
        front[i] = !dominated;
    }
    return front;
}

// Numbers at the panel's points, placed clear of each other and of every marker.
void place_numbers(Panel& p) {
    std::vector<std::pair<int, int>> anchors, sizes;
    for (std::size_t i = 0; i < p.points.size(); ++i) {
        const TextExtent e = measure(std::to_string(i + 1), kLabelSize);
        anchors.emplace_back(p.points[i].x, p.points[i].y);
        sizes.emplace_back(e.w + 2, e.h + 2);  // 1 px of air around the ink
    }
    const Box inside{p.frame.x0 + 2, p.frame.y0 + 2, p.frame.x1 - 1, p.frame.y1 - 1};
    p.labels = place_labels(anchors, sizes, inside, p.markers);
}

Panel error_panel(const Study& s, const TimeAxis& t) {
    Panel p;
    p.frame = {kLeft, kErrorTop, kWidth - kRight, kErrorTop + kPanelHeight};
    double lo = 1e30, hi = 0;
    for (const Row& r : s.rows) {
        lo = std::min(lo, std::max(kErrorFloor, r.error.rmse));
        hi = std::max(hi, std::max(kErrorFloor, r.error.rmse));
    }
    if (s.rows.empty()) lo = hi = kErrorFloor;
    p.log_min = std::floor(std::log10(lo));
    p.log_max = std::max(p.log_min + 1, std::ceil(std::log10(hi) + 1e-9));
    for (const Row& r : s.rows) {
        PlotPoint q{r.median_ms, r.error.rmse, t.x(r.median_ms), 0};
        q.y = panel_y(p, std::max(kErrorFloor, r.error.rmse));
        p.points.push_back(q);
        p.markers.push_back(marker_box(q.x, q.y));
    }
    place_numbers(p);
    return p;
}

// Changes span many decades (WIT float moves a pixel by 2e-7, World by 0.6) and are often exactly 0:
// a log axis over the nonzero ones, and under its lowest decade a floor row for "identical".
Panel change_panel(const Study& s, const TimeAxis& t) {
    Panel p;
    p.frame = {kLeft, kChangeTop, kWidth - kRight, kChangeTop + kPanelHeight};
    double lo = 1e30, hi = 0;
    for (const Row& r : s.rows)
        for (const double v : {r.vs_default.max_abs, r.vs_default.rmse})
            if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
    const bool any = hi > 0;
    const double d0 = any ? std::floor(std::log10(lo)) : -3, d1 = any ? std::ceil(std::log10(hi) + 1e-9) : 0;
    p.log_max = std::max(d0 + 1, d1);
    p.log_min = d0 - 0.8;
    p.floor_y = log_pos(std::pow(10.0, d0 - 0.5), p.log_min, p.log_max, p.frame.y1, p.frame.y0);
    auto at = [&](double ms, double v) {
        return PlotPoint{ms, v, t.x(ms), v > 0 ? panel_y(p, v) : p.floor_y};
    };
    for (const Row& r : s.rows) {
        p.points.push_back(at(r.median_ms, r.vs_default.max_abs));
        p.rmse.push_back(at(r.median_ms, r.vs_default.rmse));
        const PlotPoint &top = p.points.back(), &bottom = p.rmse.back();
        p.markers.push_back(marker_box(top.x, top.y));
        p.markers.push_back(marker_box(bottom.x, bottom.y));
        p.markers.push_back({top.x, top.y, top.x + 1, bottom.y + 1});  // the line joining them
    }
    place_numbers(p);
    return p;
}

// The key: one entry a row, in a column right of the panels, on baselines kKeyPitch apart (each box
// is its entry's ink: "(wrong)" reaches higher and lower than "default").
std::vector<Box> key_boxes(const Study& s) {
    std::vector<Box> key;
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        const TextExtent e = measure(std::to_string(i + 1) + "  " + s.rows[i].config.name, kLabelSize);
        const int x = kWidth - kRight + 12 - e.dx, y = kErrorTop + 18 + int(i) * kKeyPitch - e.dy;
        key.push_back({x, y, x + e.w, y + e.h});
    }
    return key;
}

// Draws onto a white float RGB image; throws ImageError if the font is missing.
class Canvas {
  public:
    explicit Canvas(int w, int h) : img_(w, h, kWhiteRgb, kPurpose) {}
    void line(int x0, int y0, int x1, int y1, const float* c) { img_.line(x0, y0, x1, y1, c); }
    void box(const Box& b, const float* c, bool fill) { img_.box(b.x0, b.y0, b.x1 - 1, b.y1 - 1, c, fill); }
    void text(int x, int y, const std::string& t, const float* c, int size = 14) {
        img_.label(x, y, t, size, c);
    }
    // Text whose ink fills the box (a label or key box of the layout).
    void text_in(const Box& b, const std::string& t, const float* c, int size, int pad = 0) {
        const TextExtent e = measure(t, size);
        text(b.x0 + pad + e.dx, b.y0 + pad + e.dy, t, c, size);
    }
    RenderTarget target() const { return img_.target(ColorFormat::rgba8); }

  private:
    static constexpr float kWhiteRgb[3] = {1, 1, 1};
    oiio::Canvas img_;
};

const float kWhite[3] = {1, 1, 1}, kBlack[3] = {0, 0, 0}, kGrey[3] = {0.8f, 0.8f, 0.8f},
            kRed[3] = {0.85f, 0.1f, 0.1f}, kBlue[3] = {0.1f, 0.3f, 0.8f}, kPaleRed[3] = {0.9f, 0.5f, 0.5f},
            kPaleBlue[3] = {0.45f, 0.6f, 0.9f};

// The frame, decade grid lines and their tick labels (the change panel's floor named "identical").
void draw_axes(Canvas& c, const Panel& p, const TimeAxis& t, const std::string& y_title) {
    for (double d = t.log_min; d <= t.log_max + 1e-9; ++d) {
        const int x = t.x(std::pow(10.0, d));
        c.line(x, p.frame.y0, x, p.frame.y1, kGrey);
        c.text(x - 14, p.frame.y1 + 20, sci(std::pow(10.0, d)), kBlack);
    }
    for (double d = std::ceil(p.log_min - 1e-9); d <= p.log_max + 1e-9; ++d) {
        const int y = panel_y(p, std::pow(10.0, d));
        c.line(p.frame.x0, y, p.frame.x1, y, kGrey);
        c.text(10, y + 5, sci(std::pow(10.0, d)), kBlack);
    }
    if (p.floor_y >= 0) {
        for (int x = p.frame.x0; x < p.frame.x1; x += 8) c.line(x, p.floor_y, x + 3, p.floor_y, kGrey);
        c.text(10, p.floor_y + 5, "identical", kBlack);
    }
    c.box(p.frame, kBlack, false);
    c.text(10, p.frame.y0 - 14, y_title, kBlack, 15);
}

// What the change panel's two markers mean, from x on the baseline y (the font has no squares).
void draw_marker_key(Canvas& c, int x, int y) {
    c.box(marker_box(x + kMarker, y - kMarker - 1), kBlack, true);
    c.text(x + 2 * kMarker + 6, y, "max abs", kBlack, 15);
    x += 2 * kMarker + 6 + measure("max abs", 15).w + 20;
    c.box(marker_box(x + kMarker, y - kMarker - 1), kBlack, false);
    c.text(x + 2 * kMarker + 6, y, "RMSE", kBlack, 15);
}

// Each row's number in its box, with a leader line to its point when the number had to move away or
// sits nearer another point (in a crowd); points on the same pixel share any of their numbers.
void draw_numbers(Canvas& c, const Panel& p, const std::vector<bool>& front) {
    for (std::size_t i = 0; i < p.labels.size(); ++i) {
        const Box& b = p.labels[i];
        const PlotPoint& q = p.points[i];
        const double own = distance(b, q.x, q.y);
        bool leader = own > kMarker + 3;
        for (const PlotPoint& o : p.points) leader = leader || distance(b, o.x, o.y) < own;
        if (leader) {
            const auto [nx, ny] = nearest_in(b, q.x, q.y);
            c.line(q.x, q.y, nx, ny, front[i] ? kPaleRed : kPaleBlue);
        }
        c.text_in(b, std::to_string(i + 1), front[i] ? kRed : kBlue, kLabelSize, 1);
    }
}

}  // namespace

bool overlap(const Box& a, const Box& b, int gap) {
    return a.x0 < b.x1 + gap && b.x0 < a.x1 + gap && a.y0 < b.y1 + gap && b.y0 < a.y1 + gap;
}

std::vector<Box> place_labels(const std::vector<std::pair<int, int>>& anchors,
                              const std::vector<std::pair<int, int>>& sizes, const Box& area,
                              const std::vector<Box>& keep_clear) {
    constexpr int kStep = 2;  // candidate positions every 2 px: fine enough, and quick
    std::vector<Box> placed;
    int overflow_y = area.y1 + 2;  // a full area: further labels stacked below it
    for (std::size_t i = 0; i < anchors.size(); ++i) {
        const auto [ax, ay] = anchors[i];
        const auto [w, h] = sizes[i];
        // Every position in the area, nearest first; right of the point wins a tie, then above or below.
        std::vector<std::pair<double, Box>> candidates;
        for (int y = area.y0; y + h <= area.y1; y += kStep)
            for (int x = area.x0; x + w <= area.x1; x += kStep) {
                const Box b{x, y, x + w, y + h};
                const double bias = b.x0 > ax ? 0 : b.x1 <= ax ? 1.5 : 1;  // right, above/below, left
                candidates.emplace_back(distance(b, ax, ay) + bias, b);
            }
        std::stable_sort(candidates.begin(), candidates.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        auto clear_of = [](const Box& b, const std::vector<Box>& others) {
            return std::none_of(others.begin(), others.end(), [&](const Box& o) { return overlap(b, o, 1); });
        };
        std::optional<Box> chosen;
        for (const bool markers_too : {true, false}) {  // markers given up only when the area is full
            for (const auto& [d, b] : candidates)
                if (clear_of(b, placed) && (!markers_too || clear_of(b, keep_clear))) {
                    chosen = b;
                    break;
                }
            if (chosen) break;
        }
        if (!chosen) chosen = Box{area.x0, overflow_y, area.x0 + w, overflow_y + h}, overflow_y += h + 2;
        placed.push_back(*chosen);
    }
    return placed;
}

PlotLayout plot_layout(const Study& s) {
    PlotLayout l;
    const TimeAxis t = time_axis(s);
    l.error = error_panel(s, t);
    l.change = change_panel(s, t);
    l.on_front = pareto_front(s);
    l.key = key_boxes(s);
    l.width = kWidth;
    l.height = std::max(l.change.frame.y1 + 70, (l.key.empty() ? 0 : l.key.back().y1) + 60);
    return l;
}

RenderTarget plot(const Study& s, const std::string& title) {
    const PlotLayout l = plot_layout(s);
    const TimeAxis t = time_axis(s);
    Canvas c(l.width, l.height);
    c.text(kLeft, 26, title, kBlack, 18);
    draw_axes(c, l.error, t, "RMSE vs reference (log)");
    const std::string change_title = "change vs the default configuration's image (log):";
    draw_axes(c, l.change, t, change_title);
    draw_marker_key(c, 10 + measure(change_title, 15).w + 16, l.change.frame.y0 - 14);
    c.text((kWidth - kRight) / 2 - 80, l.change.frame.y1 + 48, "median frame time, ms (log)", kBlack, 15);

    // The error panel: the Pareto front joined in red, then the points over it.
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < s.rows.size(); ++i)
        if (l.on_front[i]) front.push_back(i);
    std::sort(front.begin(), front.end(),
              [&](std::size_t a, std::size_t b) { return s.rows[a].median_ms < s.rows[b].median_ms; });
    for (std::size_t k = 1; k < front.size(); ++k) {
        const PlotPoint &a = l.error.points[front[k - 1]], &b = l.error.points[front[k]];
        c.line(a.x, a.y, b.x, b.y, kRed);
    }
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        const PlotPoint& q = l.error.points[i];
        c.box(marker_box(q.x, q.y), l.on_front[i] ? kRed : kBlue, true);
    }
    draw_numbers(c, l.error, l.on_front);

    // The change panel: max abs (filled) over RMSE (hollow), joined, for each row.
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        const float* ink = l.on_front[i] ? kRed : kBlue;
        const PlotPoint &top = l.change.points[i], &bottom = l.change.rmse[i];
        c.line(top.x, top.y, bottom.x, bottom.y, ink);
        c.box(marker_box(bottom.x, bottom.y), kWhite, true);
        c.box(marker_box(bottom.x, bottom.y), ink, false);
        c.box(marker_box(top.x, top.y), ink, true);
    }
    draw_numbers(c, l.change, l.on_front);

    for (std::size_t i = 0; i < s.rows.size(); ++i)
        c.text_in(l.key[i], std::to_string(i + 1) + "  " + s.rows[i].config.name,
                  l.on_front[i] ? kRed : kBlue, kLabelSize);
    const int below = (l.key.empty() ? kErrorTop : l.key.back().y1) + 24;
    c.text(kWidth - kRight + 12, below, "red: on the Pareto front", kRed, 13);
    c.text(kWidth - kRight + 12, below + 18, "(of time and RMSE, top)", kRed, 13);
    return c.target();
}

}  // namespace softvs::tradeoff
