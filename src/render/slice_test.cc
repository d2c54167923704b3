// Slice pictures (render/slice.h): contact labels, which slab a picture at phi shows (the slab
// after a boundary, the last one at the range end, an error outside the range) and which
// orientations `render slices` picks. The pictures themselves are tested by tests/lit/render.
#include "render/slice.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace fmp::render {
namespace {

using fmp::v1::Contact;

// A decomposition with slabs [0, 0.1], [0.1, 0.5], [0.5, 1] (rad) and nothing else.
fmp::v1::CSpace ThreeSlabs() {
  fmp::v1::CSpace cs;
  cs.set_phi_min(0);
  cs.set_phi_max(1);
  for (auto [a, b] : {std::pair{0.0, 0.1}, {0.1, 0.5}, {0.5, 1.0}}) {
    auto* s = cs.add_slabs();
    s->set_phi_begin(a);
    s->set_phi_end(b);
  }
  return cs;
}

TEST(RenderSlice, ContactLabels) {
  Contact b;
  b.set_type(Contact::TYPE_B);
  b.set_manipulated_vertex(2);
  b.set_static_object(0);
  b.set_static_edge(5);
  EXPECT_EQ(ContactLabel(b), "B m2/s0e5");
  Contact a;
  a.set_type(Contact::TYPE_A);
  a.set_static_object(1);
  a.set_static_vertex(3);
  a.set_manipulated_edge(1);
  EXPECT_EQ(ContactLabel(a), "A s1v3/m1");
  Contact bound;
  bound.set_type(Contact::TYPE_BOUND);
  bound.set_bound(Contact::BOUND_Y_MAX);
  EXPECT_EQ(ContactLabel(bound), "y=max");
}

TEST(RenderSlice, FindSlab) {
  const fmp::v1::CSpace cs = ThreeSlabs();
  SlabAt in = FindSlab(cs, 0.3, "f.pb");
  EXPECT_EQ(in.slab, 1);
  EXPECT_FALSE(in.on_boundary);
  // Exactly on a boundary, and within the tolerance below it: the slab after it.
  for (double phi : {0.5, 0.5 - 1e-10}) {
    SlabAt on = FindSlab(cs, phi, "f.pb");
    EXPECT_EQ(on.slab, 2) << phi;
    EXPECT_TRUE(on.on_boundary) << phi;
  }
  SlabAt first = FindSlab(cs, 0, "f.pb");
  EXPECT_EQ(first.slab, 0);
  EXPECT_FALSE(first.on_boundary);
  SlabAt end = FindSlab(cs, 1, "f.pb");
  EXPECT_EQ(end.slab, 2);
  EXPECT_FALSE(end.on_boundary);
}

TEST(RenderSlice, FindSlabOutsideTheRange) {
  const fmp::v1::CSpace cs = ThreeSlabs();
  try {
    FindSlab(cs, 60 * M_PI / 180, "f.pb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    EXPECT_EQ(e.file(), "f.pb");
    EXPECT_EQ(std::string(e.what()), "phi 60 deg is outside the decomposition's range [0, 57.2958] deg");
  }
  EXPECT_THROW(FindSlab(cs, -0.01, "f.pb"), Error);
  EXPECT_THROW(FindSlab(cs, NAN, "f.pb"), Error);
}

TEST(RenderSlice, FindSlabWrapsAFullCircle) {
  fmp::v1::CSpace cs;
  cs.set_full_circle(true);
  cs.set_phi_min(-M_PI);
  cs.set_phi_max(M_PI);
  for (auto [a, b] : {std::pair{-M_PI, 0.0}, {0.0, M_PI}}) {
    auto* s = cs.add_slabs();
    s->set_phi_begin(a);
    s->set_phi_end(b);
  }
  SlabAt at = FindSlab(cs, 1.5 * M_PI, "f.pb");  // 270 deg is -90 deg
  EXPECT_EQ(at.slab, 0);
  EXPECT_NEAR(at.phi_rad, -0.5 * M_PI, 1e-12);
  EXPECT_EQ(FindSlab(cs, M_PI, "f.pb").slab, 0);  // 180 deg is -180 deg
}

TEST(RenderSlice, SliceOrientationsIncludeTheGoalAndSpreadOverSlabs) {
  const fmp::v1::CSpace cs = ThreeSlabs();
  // The goal on the boundary 0.5 shows slab 2; the other two are the middles of slabs 0 and 1.
  std::vector<double> phis = SliceOrientations(cs, 0.5, 6, "f.pb");
  ASSERT_EQ(phis.size(), 3u);  // no more than there are slabs
  EXPECT_DOUBLE_EQ(phis[0], 0.05);
  EXPECT_DOUBLE_EQ(phis[1], 0.3);
  EXPECT_DOUBLE_EQ(phis[2], 0.5);
  std::vector<double> two = SliceOrientations(cs, 0.2, 2, "f.pb");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_DOUBLE_EQ(two[0], 0.2);   // the goal's
  EXPECT_DOUBLE_EQ(two[1], 0.75);  // the middle of the range, 0.5, is a boundary: slab 2
  EXPECT_EQ(SliceOrientations(cs, 0.2, 1, "f.pb"), std::vector<double>{0.2});
}

}  // namespace
}  // namespace fmp::render
