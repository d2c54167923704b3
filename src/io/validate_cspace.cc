// The structural validator of a cspace artefact (proto/cspace.proto): every index in range, three
// C-edges and three side entries per prism, two C-edges per item, slabs ordered and not
// overlapping within [phi_min, phi_max]. See io/validate.h.
#include <algorithm>
#include <string>

#include "common/error.h"
#include "io/validate.h"

namespace fmp::io {

using internal::CheckCount;
using internal::CheckIndex;
using internal::Violation;
using internal::Where;

namespace {

int VertexCount(const fmp::v1::Task& task, int object) { return task.static_objects(object).vertices_size(); }

void ValidateContact(const fmp::v1::CSpace& cs, int i, const std::string& path) {
  const fmp::v1::Contact& c = cs.contacts(i);
  const Where where{"contact", i};
  const fmp::v1::Task& task = cs.task();
  const int manipulated = task.manipulated_object().vertices_size();
  switch (c.type()) {
    case fmp::v1::Contact::TYPE_A:
      CheckIndex(path, where, "static_object", c.static_object(), task.static_objects_size(), "static objects");
      CheckIndex(path, where, "static_vertex", c.static_vertex(), VertexCount(task, c.static_object()), "vertices");
      CheckIndex(path, where, "manipulated_edge", c.manipulated_edge(), manipulated, "manipulated vertices");
      return;
    case fmp::v1::Contact::TYPE_B:
      CheckIndex(path, where, "static_object", c.static_object(), task.static_objects_size(), "static objects");
      CheckIndex(path, where, "static_edge", c.static_edge(), VertexCount(task, c.static_object()), "vertices");
      CheckIndex(path, where, "manipulated_vertex", c.manipulated_vertex(), manipulated, "manipulated vertices");
      return;
    case fmp::v1::Contact::TYPE_BOUND:
      if (c.bound() == fmp::v1::Contact::BOUND_UNSPECIFIED) Violation(path, where, "a bound contact without bound");
      return;
    default:
      Violation(path, where, "type is " + std::to_string(c.type()) + ", not A, B or BOUND");
  }
}

void ValidateCEdges(const fmp::v1::CSpace& cs, const std::string& path) {
  for (int i = 0; i < cs.cedges_size(); ++i) {
    const fmp::v1::CEdge& e = cs.cedges(i);
    const Where where{"C-edge", i};
    if (e.kind() == fmp::v1::CEdge::KIND_UNSPECIFIED) Violation(path, where, "kind is unspecified");
    CheckIndex(path, where, "contact_a", e.contact_a(), cs.contacts_size(), "contacts");
    CheckIndex(path, where, "contact_b", e.contact_b(), cs.contacts_size(), "contacts");
  }
  for (int i = 0; i < cs.critical_size(); ++i)
    for (int c : cs.critical(i).contacts())
      CheckIndex(path, Where{"critical orientation", i}, "contacts", c, cs.contacts_size(), "contacts");
}

void ValidateSlabs(const fmp::v1::CSpace& cs, const std::string& path) {
  if (!(cs.phi_min() < cs.phi_max()))
    Violation(path, "", "phi_min " + Num(cs.phi_min()) + " is not below phi_max " + Num(cs.phi_max()));
  if (!(cs.rho_mm_per_rad() > 0)) Violation(path, "", "rho_mm_per_rad is " + Num(cs.rho_mm_per_rad()) + ", not > 0");
  double previous_end = cs.phi_min();
  for (int s = 0; s < cs.slabs_size(); ++s) {
    const fmp::v1::Slab& slab = cs.slabs(s);
    const Where where{"slab", s};
    if (!(slab.phi_begin() < slab.phi_end()))
      Violation(path, where, "phi_begin " + Num(slab.phi_begin()) + " is not below phi_end " + Num(slab.phi_end()));
    if (slab.phi_begin() < previous_end)
      Violation(path, where,
                "phi_begin " + Num(slab.phi_begin()) + " is below " + Num(previous_end) +
                    (s == 0 ? " (phi_min)" : " (the end of slab " + std::to_string(s - 1) + ")") +
                    ": slabs must be ordered and not overlap");
    if (slab.phi_end() > cs.phi_max())
      Violation(path, where, "phi_end " + Num(slab.phi_end()) + " is above phi_max " + Num(cs.phi_max()));
    if (slab.free_components() < 0) Violation(path, where, "free_components is negative");
    for (int p : slab.prisms()) {
      CheckIndex(path, where, "prisms", p, cs.prisms_size(), "prisms");
      if (cs.prisms(p).slab() != s)
        Violation(path, where,
                  "lists prism " + std::to_string(p) + ", which is in slab " + std::to_string(cs.prisms(p).slab()));
    }
    for (int i : slab.items()) {
      CheckIndex(path, where, "items", i, cs.items_size(), "items");
      if (cs.items(i).slab() != s)
        Violation(path, where,
                  "lists item " + std::to_string(i) + ", which is in slab " + std::to_string(cs.items(i).slab()));
    }
    previous_end = slab.phi_end();
  }
}

void ValidatePrisms(const fmp::v1::CSpace& cs, const std::string& path) {
  for (int p = 0; p < cs.prisms_size(); ++p) {
    const fmp::v1::Prism& prism = cs.prisms(p);
    const Where where{"prism", p};
    CheckIndex(path, where, "slab", prism.slab(), cs.slabs_size(), "slabs");
    CheckCount(path, where, "cedges", prism.cedges_size(), 3);
    CheckCount(path, where, "side_items", prism.side_items_size(), 3);
    CheckCount(path, where, "side_bounds", prism.side_bounds_size(), 3);
    for (int k = 0; k < 3; ++k) {
      CheckIndex(path, where, "cedges", prism.cedges(k), cs.cedges_size(), "C-edges");
      CheckIndex(path, where, "side_items", prism.side_items(k), cs.items_size(), "items", /*allow_none=*/true);
      CheckIndex(path, where, "side_bounds", prism.side_bounds(k), cs.contacts_size(), "contacts", true);
    }
  }
}

void ValidateItems(const fmp::v1::CSpace& cs, const std::string& path) {
  for (int i = 0; i < cs.items_size(); ++i) {
    const fmp::v1::Item& item = cs.items(i);
    const Where where{"item", i};
    CheckIndex(path, where, "slab", item.slab(), cs.slabs_size(), "slabs");
    CheckIndex(path, where, "contact", item.contact(), cs.contacts_size(), "contacts");
    CheckCount(path, where, "cedges", item.cedges_size(), 2);
    for (int e : item.cedges()) CheckIndex(path, where, "cedges", e, cs.cedges_size(), "C-edges");
    CheckIndex(path, where, "prism", item.prism(), cs.prisms_size(), "prisms");
  }
}

// Whether prisms a and b share a side: a side of a whose C-edges are those of a side of b,
// reversed (both counter-clockwise).
bool ShareSide(const fmp::v1::Prism& a, const fmp::v1::Prism& b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.cedges(i) == b.cedges((j + 1) % 3) && a.cedges((i + 1) % 3) == b.cedges(j)) return true;
  return false;
}

bool ShareCEdge(const fmp::v1::Item& a, const fmp::v1::Item& b) {
  for (int e : a.cedges())
    if (e == b.cedges(0) || e == b.cedges(1)) return true;
  return false;
}

// The slabs of an adjacency's cells fit its kind: the same slab within one, consecutive slabs
// meeting at phi across a boundary, the last and the first of a full circle across the wrap.
void CheckAdjacentSlabs(const fmp::v1::CSpace& cs, const fmp::v1::Adjacency& adj, int slab_a, int slab_b,
                        const Where& where, const std::string& path) {
  auto slabs = [&] { return "slabs " + std::to_string(slab_a) + " and " + std::to_string(slab_b); };
  const int last = cs.slabs_size() - 1;
  switch (adj.kind()) {
    case fmp::v1::Adjacency::KIND_WITHIN_SLAB:
      if (slab_a != slab_b) Violation(path, where, "within one slab, but its cells are in " + slabs());
      return;
    case fmp::v1::Adjacency::KIND_ACROSS_SLAB: {
      if (slab_b != slab_a + 1 && slab_a != slab_b + 1)
        Violation(path, where, "across a slab boundary, but its cells are in " + slabs());
      double boundary = cs.slabs(std::max(slab_a, slab_b)).phi_begin();
      if (adj.phi() != boundary)
        Violation(path, where, "phi " + Num(adj.phi()) + " is not the boundary " + Num(boundary) + " of " + slabs());
      return;
    }
    case fmp::v1::Adjacency::KIND_WRAP:
      if (!cs.full_circle() || !((slab_a == last && slab_b == 0) || (slab_a == 0 && slab_b == last)))
        Violation(path, where,
                  "across the wrap, but its cells are in " + slabs() + " of " + std::to_string(cs.slabs_size()) +
                      (cs.full_circle() ? "" : " (not a full circle)"));
      return;
    default:
      Violation(path, where, "kind is unspecified");
  }
}

void ValidatePrismAdjacency(const fmp::v1::CSpace& cs, const std::string& path) {
  for (int i = 0; i < cs.prism_adjacency_size(); ++i) {
    const fmp::v1::Adjacency& adj = cs.prism_adjacency(i);
    const Where where{"prism_adjacency", i};
    CheckIndex(path, where, "a", adj.a(), cs.prisms_size(), "prisms");
    CheckIndex(path, where, "b", adj.b(), cs.prisms_size(), "prisms");
    CheckAdjacentSlabs(cs, adj, cs.prisms(adj.a()).slab(), cs.prisms(adj.b()).slab(), where, path);
    if (adj.kind() == fmp::v1::Adjacency::KIND_WITHIN_SLAB && !ShareSide(cs.prisms(adj.a()), cs.prisms(adj.b())))
      Violation(path, where,
                "prisms " + std::to_string(adj.a()) + " and " + std::to_string(adj.b()) + " share no side");
  }
}

void ValidateItemAdjacency(const fmp::v1::CSpace& cs, const std::string& path) {
  for (int i = 0; i < cs.item_adjacency_size(); ++i) {
    const fmp::v1::Adjacency& adj = cs.item_adjacency(i);
    const Where where{"item_adjacency", i};
    CheckIndex(path, where, "a", adj.a(), cs.items_size(), "items");
    CheckIndex(path, where, "b", adj.b(), cs.items_size(), "items");
    CheckAdjacentSlabs(cs, adj, cs.items(adj.a()).slab(), cs.items(adj.b()).slab(), where, path);
    if (adj.kind() == fmp::v1::Adjacency::KIND_WITHIN_SLAB && !ShareCEdge(cs.items(adj.a()), cs.items(adj.b())))
      Violation(path, where,
                "items " + std::to_string(adj.a()) + " and " + std::to_string(adj.b()) + " share no C-edge");
  }
}

}  // namespace

void ValidateCSpace(const fmp::v1::CSpace& cs, const std::string& path) {
  for (int i = 0; i < cs.contacts_size(); ++i) ValidateContact(cs, i, path);
  ValidateCEdges(cs, path);
  ValidateSlabs(cs, path);
  ValidatePrisms(cs, path);
  ValidateItems(cs, path);
  ValidatePrismAdjacency(cs, path);
  ValidateItemAdjacency(cs, path);
}

}  // namespace fmp::io
