// Configurations along the arcs of a plan, at most a given distance apart in q (cspace-query
// path): `free <arc> <x> <y> <phi>` or `contact <arc> <x> <y> <phi>`, %.17g, phi in rad.
#pragma once

#include <string>
#include <vector>

#include "cspace/model.h"
#include "graph/arcs.h"
#include "plan.pb.h"

namespace fmp::planning {

// The arc of a plan in its cell's coordinates, evaluable with graph::AtArc.
graph::CellArc CellArcOf(const fmp::v1::PlanArc& arc);

// The basic contacts a plan arc keeps (model contact ids, workspace bounds included): none for a
// free arc; an item's (the one common to its two C-edges); a C-edge's two; a flat arc's two
// (PlanArc.flat_contacts). Arc-Evaluation's nominal situation, cmd-gen's kept contacts.
std::vector<int> ArcContacts(const fmp::v1::PlanArc& arc);

// A configuration lies on a basic contact's face (its segment of reference points at its
// orientation) within this distance, mm: the arcs' ends are computed from their cells'
// coordinates, to rounding.
constexpr double kOnContactMm = 1e-6;
// The basic contacts with a force (no workspace bound) whose face holds configuration c, to
// kOnContactMm (model contact ids): the contact situation an arc ends in.
std::vector<int> ContactsAt(const cspace::Model& model, const graph::Config& c);

// Whether basic contact k's face at c has the normal of one of `others` there (model contact ids;
// to kSameFaceNormalDot): the same face, an edge of M flush on an edge of S (its two vertex-on-edge
// contacts) or the next flush section of a face along the same line.
bool OnFaceOf(const cspace::Model& model, int k, const std::vector<int>& others, const graph::Config& c, double rho);

// ContactsAt over a grid of the contacts' static features (built once; the same contacts in the
// same order): a large task has hundreds of thousands of contacts, and Arc-Evaluation asks at
// every arc's end and every configuration it tests against a contact goal.
class ContactLocator {
 public:
  explicit ContactLocator(const cspace::Model& model);
  std::vector<int> At(const graph::Config& c) const;

 private:
  const cspace::Model& model_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;  // contact ids whose feature lies within reach of the cell
};

// The number of configurations PlanPathText prints at step_mm, predicted from the arcs' lengths in
// q before any is computed: the subdivision halves a piece until it is at most step_mm long, so
// each arc gives at most 9 + 2 * length / step_mm lines. Infinite for a non-finite length.
double PredictPathConfigs(const fmp::v1::Plan& plan, double step_mm, const std::string& path);

// Default of cspace-query path --max-configs: about 150 MB of text.
constexpr long kDefaultMaxPathConfigs = 2000000;

// Configurations along every arc, at most step_mm apart in q. Refuses (fmp::Error, kDataError,
// naming --max-configs) as soon as it would print more than max_configs lines (<= 0: no limit):
// the prediction above is an estimate from 64 pieces per arc, and an arc whose C-edges nearly
// lose their solution (e.g. a hand-edited plan) can be far longer than it says.
std::string PlanPathText(const fmp::v1::Plan& plan, double step_mm, const std::string& path, long max_configs = 0);

}  // namespace fmp::planning
