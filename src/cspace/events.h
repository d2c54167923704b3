// Candidate critical orientations, each computed from its equation (DESIGN.md section 2,
// "Critical orientations and slabs"): an edge of M parallel to an edge of S (closed form), three
// contact faces meeting (roots of det [N1 h1; N2 h2; N3 h3](phi), a trigonometric polynomial of
// degree <= 3, solved as a polynomial of degree <= 6 in tan(psi/2)), and the ends of the range.
// Candidate triples are pruned by the bounding boxes their contact segments sweep.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "cspace.pb.h"
#include "cspace/cedge.h"
#include "cspace/model.h"

namespace fmp::cspace {

struct Candidate {
  double phi = 0;  // rad
  fmp::v1::CriticalKind kind = fmp::v1::CRITICAL_KIND_UNSPECIFIED;
  std::vector<int> contacts;
  // A closed-form parallel orientation lies within kPhiTolerance (also when the kind kept is
  // RANGE_END).
  bool at_parallel = false;
  // The largest certified disc (rad) of a cluster of triple-contact roots (multiplicity >= 2)
  // merged into this orientation (TripleRoots; in double precision a multiple root is only known
  // to such a disc, ~1e-7 rad, and the rounding of a scaled or turned input may split it into
  // real roots that far apart), 0 if none; and the contacts of those triples, sorted.
  double cluster_rad = 0;
  std::vector<int> cluster_contacts;
};

struct CandidateStats {
  long parallel = 0;
  long triples_tested = 0;
  long triple_roots = 0;
  long triple_events = 0;
};

// Work budgets of the candidate enumeration (cspace-build --max-triples, --max-slab-work); <= 0:
// none. Exceeding one throws fmp::Error (kDataError) naming the option, before the work is done.
struct CandidateBudget {
  long max_triples = 0;    // the pairs of box-neighbours of each contact, summed over the 5-degree
                           // chunks: a bound on the triples enumerated (those tested are fewer)
  long max_slab_work = 0;  // parallel orientations in the range x active contacts: a lower bound
                           // on slabs times the contacts each slice is built from
  std::string file;        // for messages
};

// Sorted by phi, within the model's phi range (ends included), merged within kPhiTolerance.
std::vector<Candidate> CriticalCandidates(const Model& model, CandidateStats* stats = nullptr,
                                          const CandidateBudget& budget = {});

// Real roots in (lo, hi) of f(phi) = det [N1 h1; N2 h2; N3 h3] for three faces, sorted, distinct;
// exposed for tests. Returns nothing when f vanishes identically. A root at one of `parallel`
// (closed-form parallel orientations, often a multiple root) is that orientation exactly; so is a
// cluster of roots there that a certified disc of at most kRootClusterRad (Pellet's theorem)
// holds, each such cluster of multiplicity >= 2 reported in *clusters as (phi, radius in rad), and
// every orientation of `parallel` where a cluster (any multiplicity) was certified in *certified.
std::vector<double> TripleRoots(const Face& f1, const Face& f2, const Face& f3, double lo, double hi,
                                const std::vector<double>& parallel = {},
                                std::vector<std::pair<double, double>>* clusters = nullptr,
                                std::vector<double>* certified = nullptr);

// The cluster of roots at z of a polynomial (lowest power first) whose coefficients are known to
// coef_err (events.cc ClusterAt): the least m >= 1 such that a_0 .. a_(m-1) (Taylor
// coefficients at z) vanish within their error bounds, and the least radius r <= r_max for which
// Pellet's theorem certifies exactly m roots, with multiplicity, in |t - z| < r. False if none.
bool CertifyRootCluster(const std::vector<double>& poly, const std::vector<double>& coef_err, double z, double r_max,
                        int* m, double* r);

// Certification by algebra: the real roots in (lo, hi), sorted, of the signed area of
// the triangle of three C-edges (task-local frame), a trigonometric polynomial in phi once
// multiplied by the three C-edges' 2x2 determinants (degree <= 6, a polynomial of degree <= 12 in
// tan(psi/2)): between two consecutive roots the area keeps its sign.
std::vector<double> TriangleAreaRoots(const Model& model, const std::array<const CEdgeDef*, 3>& e, double lo,
                                      double hi);

}  // namespace fmp::cspace
