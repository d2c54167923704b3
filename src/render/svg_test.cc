// The SVG writer (render/svg.h): the world -> page transform, number formatting and escaping,
// scale-bar lengths, and the greedy label placer (placed labels never overlap each other, a
// reserved area, a reserved segment or a leader line, and stay inside the bounds).
#include "render/svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "common/error.h"

namespace fmp::render {
namespace {

void ExpectNear(Vec2 a, Vec2 b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

TEST(SvgTransform, FitCentresAndFlipsY) {
  // A 10 x 5 mm world into a 200 x 200 px page: 20 px/mm, limited by the width, centred
  // vertically; the world's y up is the page's y down.
  geometry::BBox world{0, 0, 10, 5};
  Transform t = Transform::Fit(world, Rect{0, 0, 200, 200});
  EXPECT_DOUBLE_EQ(t.scale(), 20);
  ExpectNear(t.PageFromWorld(Vec2{0, 0}), {0, 150});
  ExpectNear(t.PageFromWorld(Vec2{10, 5}), {200, 50});
  ExpectNear(t.PageFromWorld(Vec2{5, 2.5}), {100, 100});
  // Going up in the world is going up the page.
  EXPECT_LT(t.PageFromWorld(Vec2{0, 1}).y, t.PageFromWorld(Vec2{0, 0}).y);
  Rect r = t.PageFromWorld(world);
  EXPECT_DOUBLE_EQ(r.x0, 0);
  EXPECT_DOUBLE_EQ(r.y0, 50);
  EXPECT_DOUBLE_EQ(r.x1, 200);
  EXPECT_DOUBLE_EQ(r.y1, 150);
}

TEST(SvgTransform, FitTallWorldIsLimitedByHeight) {
  geometry::BBox world{-3, -40, 1, 60};
  Rect page{10, 20, 410, 220};
  Transform t = Transform::Fit(world, page);
  EXPECT_DOUBLE_EQ(t.scale(), 2);  // 200 px / 100 mm
  Rect r = t.PageFromWorld(world);
  EXPECT_NEAR(r.y0, 20, 1e-9);
  EXPECT_NEAR(r.y1, 220, 1e-9);
  EXPECT_NEAR(0.5 * (r.x0 + r.x1), 210, 1e-9);  // centred horizontally
  EXPECT_TRUE(page.Inflated(1e-9).Contains(r));
}

TEST(SvgTransform, RoundTrip) {
  Transform t = Transform::Fit(geometry::BBox{-55, -20, 55, 50}, Rect{16, 94, 916, 666});
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int k = 0; k < 100; ++k) {
    Vec2 p{u(rng), u(rng)};
    ExpectNear(t.WorldFromPage(t.PageFromWorld(p)), p, 1e-9);
  }
}

TEST(SvgTransform, DegenerateWorldIsWidened) {
  Transform t = Transform::Fit(geometry::BBox{3, 4, 3, 4}, Rect{0, 0, 100, 100});
  EXPECT_DOUBLE_EQ(t.scale(), 100);
  ExpectNear(t.PageFromWorld(Vec2{3, 4}), {50, 50});
}

// A picture never holds a non-finite number: Fmt refuses one as an internal error (the readers'
// bounds keep every drawn number finite); numbers too large for fixed notation keep their value.
TEST(Svg, FmtRefusesNonFiniteNumbers) {
  for (double v : {double(NAN), double(INFINITY), -double(INFINITY)}) {
    try {
      Fmt(v);
      ADD_FAILURE() << "Fmt(" << v << ") did not throw";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kInternal);
    }
  }
  EXPECT_EQ(Fmt(1e20), "1.000000e+20");
  EXPECT_EQ(std::stod(Fmt(-3e300)), -3e300);
}

TEST(Svg, FmtAndEscape) {
  EXPECT_EQ(Fmt(12.5), "12.5");
  EXPECT_EQ(Fmt(3), "3");
  EXPECT_EQ(Fmt(-0.25), "-0.25");
  EXPECT_EQ(Fmt(-0.001), "0");
  EXPECT_EQ(Fmt(1.005e3), "1005");
  EXPECT_EQ(XmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
}

TEST(Svg, NiceLength) {
  EXPECT_DOUBLE_EQ(NiceLength(12), 10);
  EXPECT_DOUBLE_EQ(NiceLength(16), 20);
  EXPECT_DOUBLE_EQ(NiceLength(37), 50);
  EXPECT_DOUBLE_EQ(NiceLength(80), 100);
  EXPECT_DOUBLE_EQ(NiceLength(0.26), 0.2);
  EXPECT_DOUBLE_EQ(NiceLength(0), 1);
}

TEST(Svg, SegmentMeetsRect) {
  Rect r{0, 0, 10, 10};
  EXPECT_TRUE(SegmentMeetsRect({-5, 5}, {15, 5}, r));  // through
  EXPECT_TRUE(SegmentMeetsRect({2, 2}, {3, 3}, r));    // inside
  EXPECT_FALSE(SegmentMeetsRect({-5, -1}, {15, -1}, r));
  EXPECT_FALSE(SegmentMeetsRect({11, 0}, {20, 10}, r));
  EXPECT_TRUE(SegmentMeetsRect({-5, 5}, {5, 15}, r));  // cuts the corner at (0, 10)
  EXPECT_FALSE(SegmentMeetsRect({-5, 6}, {4, 15.5}, r));
}

TEST(Svg, DocumentIsClosed) {
  SvgDocument doc(100, 50);
  doc.SetTitle("a < b");
  doc.BeginGroup("outer");
  doc.BeginGroup("inner");
  Style s;
  s.fill = "#abc";
  s.tooltip = "prism 3";
  s.css_class = "prism";
  doc.Polygon({{0, 0}, {10, 0}, {0, 10}}, s);
  TextStyle ts;
  doc.Text({1, 2}, "x & y", ts);
  std::string out = doc.str();
  EXPECT_NE(out.find("<title>a &lt; b</title>"), std::string::npos);
  EXPECT_NE(
      out.find("<polygon points=\"0,0 10,0 0,10\" fill=\"#abc\" class=\"prism\"><title>prism 3</title></polygon>"),
      std::string::npos);
  EXPECT_NE(out.find(">x &amp; y</text>"), std::string::npos);
  // Both open groups are closed before the end of the document.
  size_t opens = 0, closes = 0;
  for (size_t p = 0; (p = out.find("<g", p)) != std::string::npos; ++p) ++opens;
  for (size_t p = 0; (p = out.find("</g>", p)) != std::string::npos; ++p) ++closes;
  EXPECT_EQ(opens, 2u);
  EXPECT_EQ(closes, 2u);
  EXPECT_EQ(out.substr(out.size() - 7), "</svg>\n");
}

// No two placed labels overlap; all stay inside the bounds and off the reserved areas,
// segments and leader lines.
void ExpectValidPlacement(const LabelPlacer& placer, const Rect& bounds, const std::vector<Rect>& reserved,
                          const std::vector<std::pair<Vec2, Vec2>>& segments) {
  const auto& placed = placer.placed();
  for (size_t i = 0; i < placed.size(); ++i) {
    EXPECT_TRUE(bounds.Contains(placed[i].box)) << placed[i].text;
    for (const Rect& r : reserved) EXPECT_FALSE(placed[i].box.Overlaps(r)) << placed[i].text;
    for (const auto& s : segments) EXPECT_FALSE(SegmentMeetsRect(s.first, s.second, placed[i].box));
    for (size_t j = 0; j < placed.size(); ++j) {
      if (i == j) continue;
      EXPECT_FALSE(placed[i].box.Overlaps(placed[j].box)) << placed[i].text << " and " << placed[j].text;
      if (placed[j].leader) {
        Vec2 foot = NearestPoint(placed[j].box, placed[j].anchor);
        EXPECT_FALSE(SegmentMeetsRect(placed[j].anchor, foot, placed[i].box))
            << "leader of " << placed[j].text << " under " << placed[i].text;
      }
    }
  }
}

TEST(SvgLabelPlacer, CrowdedAnchorNoOverlaps) {
  // Forty labels at one anchor: the first ones go around it, the rest further out, and those
  // that find no room are skipped; none overlap.
  Rect bounds{0, 0, 400, 300};
  LabelPlacer placer(bounds);
  Rect reserved{190, 140, 210, 160};  // a marker at the anchor
  placer.Reserve(reserved);
  for (int k = 0; k < 40; ++k) placer.Place({200, 150}, "B m" + std::to_string(k) + "/s0e5", 12, 9);
  EXPECT_EQ(static_cast<int>(placer.placed().size()) + placer.skipped(), 40);
  EXPECT_GE(placer.placed().size(), 8u);
  EXPECT_GT(placer.skipped(), 0);
  ExpectValidPlacement(placer, bounds, {reserved}, {});
}

TEST(SvgLabelPlacer, RandomAnchorsNoOverlaps) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> ux(0, 600), uy(0, 400);
  Rect bounds{0, 0, 600, 400};
  LabelPlacer placer(bounds);
  std::vector<std::pair<Vec2, Vec2>> segments;
  for (int k = 0; k < 30; ++k) {
    Vec2 a{ux(rng), uy(rng)}, b{a.x + 30, a.y + 10};
    placer.ReserveSegment(a, b, 1.5);
    segments.push_back({a, b});
  }
  for (int k = 0; k < 200; ++k) placer.Place({ux(rng), uy(rng)}, "A s0v" + std::to_string(k) + "/m1", 11, 8, {0, -1});
  EXPECT_EQ(static_cast<int>(placer.placed().size()) + placer.skipped(), 200);
  EXPECT_GT(placer.placed().size(), 50u);
  ExpectValidPlacement(placer, bounds, {}, segments);
}

TEST(SvgLabelPlacer, PrefersTheGivenDirectionAndTouchesTheAnchor) {
  LabelPlacer placer(Rect{0, 0, 300, 300});
  auto l = placer.Place({150, 150}, "goal", 12, 9, {0, 1});  // page down
  ASSERT_TRUE(l);
  EXPECT_GT(l->box.y0, 150);  // below the anchor
  EXPECT_LT(l->box.x0, 150);  // centred on it horizontally
  EXPECT_GT(l->box.x1, 150);
  EXPECT_FALSE(l->leader);
  EXPECT_DOUBLE_EQ(l->size_px, 12);
}

TEST(SvgLabelPlacer, ShrinksThenSkips) {
  // The bounds are narrower than the text at 12 px (10 characters, about 73 px), wide enough at
  // a smaller size.
  LabelPlacer placer(Rect{0, 0, 64, 40});
  auto l = placer.Place({32, 20}, "ABCDEFGHIJ", 12, 6);
  ASSERT_TRUE(l);
  EXPECT_LT(l->size_px, 12);
  EXPECT_GE(l->size_px, 6);
  // No size down to 11 px fits: skipped.
  LabelPlacer tight(Rect{0, 0, 64, 40});
  EXPECT_FALSE(tight.Place({32, 20}, "ABCDEFGHIJ", 12, 11));
  EXPECT_EQ(tight.skipped(), 1);
}

TEST(SvgLabelPlacer, LeaderWhenPushedAway) {
  // A reserved ring around the anchor pushes the label out: it gets a leader line.
  LabelPlacer placer(Rect{0, 0, 300, 300});
  placer.Reserve(Rect{130, 130, 170, 170});
  auto l = placer.Place({150, 150}, "x", 12, 9);
  ASSERT_TRUE(l);
  EXPECT_TRUE(l->leader);
  EXPECT_FALSE(l->box.Overlaps(Rect{130, 130, 170, 170}));
}

}  // namespace
}  // namespace fmp::render
