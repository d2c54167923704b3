// Contact identification: the disk-capsule intersection test against a dense grid, and the
// Contact Configuration Domains' outer-bound claim checked in sampled worlds: wherever a contact
// really occurs (the placed polygons of a perturbed task touch, decided exactly by
// io::CheckPlacementExact), every observation within the robot's uncertainty is compatible with it.
#include "uncertainty/contact_domain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/task.h"

namespace fmp::uncertainty {
namespace {

using cspace::Vec2;

TEST(CapsulesMeet, AgreesWithADenseGrid) {
  std::mt19937 rng(606);  // seed
  std::uniform_real_distribution<double> u(-3, 3), ur(0.05, 1.5);
  const double h = 0.01;  // grid step, mm
  int meet = 0, disagree = 0;
  for (int t = 0; t < 400; ++t) {
    std::vector<Capsule> sets;
    sets.push_back({{u(rng) / 3, u(rng) / 3}, {}, ur(rng)});
    sets[0].b = sets[0].a;
    for (int k = 0; k < 2; ++k) sets.push_back({{u(rng), u(rng)}, {u(rng), u(rng)}, ur(rng) / 2});
    if (t % 5 == 0)
      sets[2].b = {sets[2].a.x + (sets[1].b.x - sets[1].a.x), sets[2].a.y + (sets[1].b.y - sets[1].a.y)};  // parallel
    bool fast = CapsulesMeet(sets, 1e-9);
    // Grid: a point within all sets shrunk by h proves "meet"; none within all sets widened by h
    // proves "apart". In between the grid cannot tell: skipped.
    bool in_shrunk = false, in_widened = false;
    const Vec2 c = sets[0].a;
    const double R = sets[0].r;
    for (double x = c.x - R; x <= c.x + R; x += h)
      for (double y = c.y - R; y <= c.y + R; y += h) {
        double worst = -INFINITY;
        for (const Capsule& s : sets) worst = std::max(worst, geometry::PointSegmentDistance({x, y}, s.a, s.b) - s.r);
        in_shrunk |= worst <= -h;
        in_widened |= worst <= h;
      }
    if (in_shrunk) {
      EXPECT_TRUE(fast) << "case " << t;
    }
    if (!in_widened) {
      EXPECT_FALSE(fast) << "case " << t;
    }
    disagree += in_shrunk != in_widened;
    meet += fast;
  }
  EXPECT_GT(meet, 40);
  EXPECT_LT(meet, 360);
  EXPECT_LT(disagree, 40);
}

// A world of the task's declaration, written out here from its definition (task.proto): per
// vertex, every vertex within its disk (eps_s static, eps_m manipulated) uniformly; placement,
// each part turned within theta about its vertex centroid and moved within eps, then every vertex
// within sigma. A third of the draws take their bounds (the extreme worlds).
io::TaskModel Perturbed(const io::TaskModel& task, std::mt19937& rng) {
  io::TaskModel t = task;
  std::uniform_real_distribution<double> u01(0, 1);
  auto disk = [&](double eps) {
    double a = 2 * M_PI * u01(rng), r = u01(rng) < 1.0 / 3 ? eps : eps * std::sqrt(u01(rng));
    return Vec2{r * std::cos(a), r * std::sin(a)};
  };
  auto deviate = [&](geometry::Ring& ring, double eps, double theta, double sigma) {
    if (task.deviation == io::DeviationModel::kPerVertex) {
      for (Vec2& p : ring) p = p + disk(eps);
      return;
    }
    Vec2 c{0, 0};
    for (Vec2 p : ring) c = c + p;
    c = (1.0 / ring.size()) * c;
    const double th = u01(rng) < 1.0 / 3 ? (u01(rng) < 0.5 ? -theta : theta) : theta * (2 * u01(rng) - 1);
    const Vec2 shift = disk(eps);
    for (Vec2& p : ring) p = c + geometry::Rotate(th, p - c) + shift + disk(sigma);
  };
  for (auto& s : t.statics) deviate(s.ring, task.eps_s_mm, task.theta_s_rad, task.sigma_s_mm);
  deviate(t.manipulated.ring, task.eps_m_mm, task.theta_m_rad, task.sigma_m_mm);
  return t;
}

io::TaskModel Task(const std::string& name) {
  const std::string path = name.find('/') == std::string::npos ? "/samples/" + name + "/task.txtpb" : "/" + name;
  return io::LoadTask(std::string(FMP_SOURCE_DIR) + path);
}

void CheckOuterBound(const std::string& sample, uint32_t seed, int worlds) {
  io::TaskModel task = Task(sample);
  cspace::Model model(task);
  ContactIndex index(model, Bounds::FromTask(task));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  int checked = 0;
  for (int w = 0; w < worlds; ++w) {
    io::TaskModel real = Perturbed(task, rng);
    cspace::Model real_model(real);
    ASSERT_EQ(real_model.contacts().size(), model.contacts().size());
    for (int tries = 0; tries < 20; ++tries) {
      int k = std::uniform_int_distribution<int>(0, static_cast<int>(index.contacts().size()) - 1)(rng);
      double phi = task.phi_min + (task.phi_max - task.phi_min) * u01(rng);
      Vec2 p0, p1;
      real_model.contacts()[index.contacts()[k].id].Segment(phi, &p0, &p1);
      double s = u01(rng);
      Vec2 p = p0 + s * (p1 - p0);
      // Touching within the contact-goal tolerances (io/task.h): a real contact, up to rounding.
      if (io::CheckPlacement(real, {p.x, p.y, phi}, /*contact_goal=*/true).state !=
          io::PlacementCheck::State::kTouching)
        continue;
      // The contact occurs in this world at (p, phi); the robot observes within its bounds.
      double a = 2 * M_PI * u01(rng), r = task.eps_pr_mm * std::sqrt(u01(rng));
      Configuration c_o = {p.x + r * std::cos(a), p.y + r * std::sin(a), phi + task.eps_phir_rad * (2 * u01(rng) - 1)};
      std::vector<int> compatible = index.CompatibleContacts(c_o);
      EXPECT_TRUE(std::count(compatible.begin(), compatible.end(), k))
          << sample << " world " << w << " contact " << index.contacts()[k].label;
      ++checked;
    }
  }
  EXPECT_GT(checked, worlds / 2) << sample;
}

// Two contacts at once: every vertex of a perturbed world's free slice between two contact edges is
// a configuration where both hold; observed within the robot's bounds, the pair is compatible
// (one robot deviation; a shared vertex has one deviation).
void CheckPairOuterBound(const std::string& sample, uint32_t seed, int worlds, bool expect_shared = true) {
  io::TaskModel task = Task(sample);
  cspace::Model model(task);
  ContactIndex index(model, Bounds::FromTask(task));
  std::vector<int> of_model(model.contacts().size(), -1);
  for (int k = 0; k < static_cast<int>(index.contacts().size()); ++k) of_model[index.contacts()[k].id] = k;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  int checked = 0, shared = 0;
  for (int w = 0; w < worlds; ++w) {
    io::TaskModel real = Perturbed(task, rng);
    cspace::Model real_model(real);
    double phi = task.phi_min + (task.phi_max - task.phi_min) * u01(rng);
    geometry::FreeSlice slice = real_model.FreeSliceAt(phi);
    for (const auto& comp : slice.components) {
      std::vector<const geometry::Loop*> loops = {&comp.outer};
      for (const auto& h : comp.holes) loops.push_back(&h);
      for (const geometry::Loop* loop : loops) {
        const size_t n = loop->vertices.size();
        for (size_t v = 0; v < n; ++v) {
          int a = loop->labels[(v + n - 1) % n], b = loop->labels[v];
          if (a < 0 || b < 0 || of_model[a] < 0 || of_model[b] < 0) continue;  // bounds, reflex vertices
          int i = std::min(of_model[a], of_model[b]), j = std::max(of_model[a], of_model[b]);
          Vec2 p = loop->vertices[v];
          double ang = 2 * M_PI * u01(rng), r = task.eps_pr_mm * std::sqrt(u01(rng));
          Configuration c_o = {p.x + r * std::cos(ang), p.y + r * std::sin(ang),
                               phi + task.eps_phir_rad * (2 * u01(rng) - 1)};
          EXPECT_TRUE(index.ContactIdentification(c_o, {{i, j}}))
              << sample << " world " << w << ": " << index.contacts()[i].label << " + " << index.contacts()[j].label;
          ++checked;
          const BasicContact &ci = index.contacts()[i], &cj = index.contacts()[j];
          shared += (!ci.type_a && !cj.type_a && ci.manipulated_feature == cj.manipulated_feature) ||
                    (ci.type_a && cj.type_a && ci.static_object == cj.static_object &&
                     ci.static_feature == cj.static_feature);
        }
      }
    }
  }
  EXPECT_GT(checked, worlds) << sample;
  if (expect_shared) {
    EXPECT_GT(shared, 0) << sample;
  }  // pairs with a shared vertex were among them
}

// Placement worlds keep the hole's shape: the peg never reaches into a corner with one vertex at two
// faces at a random orientation, so no pair with a shared vertex occurs (the other tasks have them).
TEST(ContactIndex, PairOuterBoundOnPegInHole) { CheckPairOuterBound("peg-in-hole", 11, 60, /*expect_shared=*/false); }
TEST(ContactIndex, PairOuterBoundOnPerVertexPegInHole) {
  CheckPairOuterBound("tests/tasks/peg-in-hole-per-vertex.txtpb", 13, 60);
}
TEST(ContactIndex, PairOuterBoundOnLPeg) { CheckPairOuterBound("l-peg", 12, 60); }

TEST(ContactIndex, OuterBoundOnPegInHole) { CheckOuterBound("peg-in-hole", 1, 150); }
TEST(ContactIndex, OuterBoundOnPerVertexPegInHole) {
  CheckOuterBound("tests/tasks/peg-in-hole-per-vertex.txtpb", 3, 150);
}
TEST(ContactIndex, OuterBoundOnLPeg) { CheckOuterBound("l-peg", 2, 150); }

// The grid returns what testing every contact returns.
TEST(ContactIndex, GridFindsWhatAFullScanFinds) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/pocket-field/task.txtpb");
  cspace::Model model(task);
  ContactIndex index(model, Bounds::FromTask(task));
  std::mt19937 rng(3);  // seed
  std::uniform_real_distribution<double> ux(task.x_min, task.x_max), uy(task.y_min, task.y_max),
      up(task.phi_min, task.phi_max);
  int found = 0;
  for (int t = 0; t < 2000; ++t) {
    Configuration c = {ux(rng), uy(rng), up(rng)};
    std::vector<int> fast = index.CompatibleContacts(c), slow;
    for (int k = 0; k < static_cast<int>(index.contacts().size()); ++k)
      if (index.ContactIdentification(c, {{k}})) slow.push_back(k);
    EXPECT_EQ(fast, slow) << t;
    found += !fast.empty();
  }
  EXPECT_GT(found, 100);
}

}  // namespace
}  // namespace fmp::uncertainty
