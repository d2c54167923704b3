// Integrity and structural validation of artefacts (io/validate.h, io/artefact.h): the generic
// field checks, the write-side finiteness assertion, sealing and digest verification, and the
// cspace validator on a small hand-made decomposition.
#include "io/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "common/error.h"
#include "io/artefact.h"

namespace fmp::io {
namespace {

struct Thrown {
  ExitCode code = ExitCode::kOk;
  std::string message;
};

Thrown Throws(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return {e.code(), e.what()};
  }
  return {};
}

// One slab, one prism on three C-edges (bound corners), one item on two of them: the smallest
// decomposition every index of which can be broken.
fmp::v1::CSpace SmallCSpace() {
  fmp::v1::CSpace cs;
  *cs.mutable_header() = MakeHeader(fmp::v1::ARTEFACT_KIND_CSPACE, "test", {});
  cs.mutable_task()->add_static_objects()->add_vertices();
  cs.mutable_task()->mutable_manipulated_object()->add_vertices();
  cs.set_rho_mm_per_rad(10);
  cs.set_phi_min(-1);
  cs.set_phi_max(1);
  for (auto bound : {fmp::v1::Contact::BOUND_X_MIN, fmp::v1::Contact::BOUND_X_MAX, fmp::v1::Contact::BOUND_Y_MIN}) {
    auto* c = cs.add_contacts();
    c->set_type(fmp::v1::Contact::TYPE_BOUND);
    c->set_bound(bound);
  }
  for (int k = 0; k < 3; ++k) {
    auto* e = cs.add_cedges();
    e->set_kind(fmp::v1::CEdge::KIND_BOUND_CORNER);
    e->set_contact_a(k);
    e->set_contact_b((k + 1) % 3);
  }
  auto* slab = cs.add_slabs();
  slab->set_phi_begin(-1);
  slab->set_phi_end(1);
  slab->add_prisms(0);
  slab->add_items(0);
  auto* prism = cs.add_prisms();
  for (int k = 0; k < 3; ++k) {
    prism->add_cedges(k);
    prism->add_side_items(k == 0 ? 0 : -1);
    prism->add_side_bounds(-1);
  }
  auto* item = cs.add_items();
  item->set_contact(0);
  item->add_cedges(0);
  item->add_cedges(1);
  return cs;
}

TEST(CheckFieldsTest, NamesTheFirstNonFiniteNumberByItsPath) {
  fmp::v1::CSpace cs = SmallCSpace();
  EXPECT_EQ(Throws([&] { CheckFields(cs, "cs.pb"); }).code, ExitCode::kOk);
  cs.mutable_slabs(0)->set_phi_end(NAN);
  Thrown t = Throws([&] { CheckFields(cs, "cs.pb"); });
  EXPECT_EQ(t.code, ExitCode::kDataError);
  EXPECT_EQ(t.message, "field 'slabs[0].phi_end' is nan; numbers must be finite");
  EXPECT_EQ(FirstNonFinite(cs), "slabs[0].phi_end = nan");
  cs.mutable_slabs(0)->set_phi_end(-INFINITY);
  EXPECT_EQ(FirstNonFinite(cs), "slabs[0].phi_end = -inf");
}

TEST(CheckFieldsTest, RefusesUnknownEnumValuesAndUnknownFields) {
  fmp::v1::CSpace cs = SmallCSpace();
  cs.mutable_cedges(1)->set_kind(static_cast<fmp::v1::CEdge::Kind>(17));
  EXPECT_EQ(Throws([&] { CheckFields(cs, "cs.pb"); }).message,
            "field 'cedges[1].kind' is 17, not a value of fmp.v1.CEdge.Kind");
  cs = SmallCSpace();
  cs.mutable_prisms(0)->GetReflection()->MutableUnknownFields(cs.mutable_prisms(0))->AddVarint(99, 1);
  EXPECT_EQ(Throws([&] { CheckFields(cs, "cs.pb"); }).message,
            "field number 99 of 'prisms[0]' is unknown to this build (unknown fields are refused in every format)");
}

TEST(SerializeTest, WritingANonFiniteNumberIsAnInternalError) {
  fmp::v1::CSpace cs = SmallCSpace();
  cs.mutable_cedges(2)->mutable_static_point()->set_y(NAN);
  Thrown t = Throws([&] { Serialize(cs, Format::kBinary); });
  EXPECT_EQ(t.code, ExitCode::kInternal);
  EXPECT_NE(t.message.find("cedges[2].static_point.y = nan"), std::string::npos) << t.message;
}

TEST(SealTest, SerializeSealsAndADifferentPayloadIsRefusedWithBothDigests) {
  fmp::v1::CSpace cs = SmallCSpace();
  fmp::v1::CSpace read;
  ASSERT_TRUE(read.ParseFromString(Serialize(cs, Format::kBinary)));
  EXPECT_EQ(read.header().payload_sha256(), ContentDigest(cs));
  EXPECT_EQ(Throws([&] { CheckPayloadDigest("cs.pb", fmp::v1::ARTEFACT_KIND_CSPACE, read.header(), read); }).code,
            ExitCode::kOk);
  fmp::v1::CSpace edited = read;
  edited.set_rho_mm_per_rad(11);
  Thrown t = Throws([&] { CheckPayloadDigest("cs.pb", fmp::v1::ARTEFACT_KIND_CSPACE, edited.header(), edited); });
  EXPECT_EQ(t.code, ExitCode::kCorrupt);
  EXPECT_NE(t.message.find(ContentDigest(cs)), std::string::npos) << t.message;
  EXPECT_NE(t.message.find(ContentDigest(edited)), std::string::npos) << t.message;
  // No digest at all: refused, except for a task.
  edited.mutable_header()->clear_payload_sha256();
  EXPECT_EQ(Throws([&] { CheckPayloadDigest("cs.pb", fmp::v1::ARTEFACT_KIND_CSPACE, edited.header(), edited); }).code,
            ExitCode::kCorrupt);
  fmp::v1::Task task;
  EXPECT_EQ(Throws([&] { CheckPayloadDigest("t.pb", fmp::v1::ARTEFACT_KIND_TASK, fmp::v1::Header(), task); }).code,
            ExitCode::kOk);
}

TEST(ValidateCSpaceTest, AcceptsTheSmallDecomposition) {
  EXPECT_EQ(Throws([] { ValidateCSpace(SmallCSpace(), "cs.pb"); }).message, "");
}

TEST(ValidateCSpaceTest, NamesTheFirstViolation) {
  struct Case {
    std::function<void(fmp::v1::CSpace*)> edit;
    std::string message;
  };
  const Case cases[] = {
      {[](fmp::v1::CSpace* c) { c->mutable_prisms(0)->mutable_cedges()->RemoveLast(); },
       "prism 0: cedges has 2 entries, expected 3"},
      {[](fmp::v1::CSpace* c) { c->mutable_prisms(0)->set_cedges(1, 3); },
       "prism 0: cedges is 3, not an index into the 3 C-edges"},
      {[](fmp::v1::CSpace* c) { c->mutable_prisms(0)->set_side_items(1, 1); },
       "prism 0: side_items is 1, not an index into the 1 items (or -1)"},
      {[](fmp::v1::CSpace* c) { c->mutable_items(0)->add_cedges(2); }, "item 0: cedges has 3 entries, expected 2"},
      {[](fmp::v1::CSpace* c) { c->mutable_cedges(0)->set_contact_b(-1); },
       "C-edge 0: contact_b is -1, not an index into the 3 contacts"},
      {[](fmp::v1::CSpace* c) { c->mutable_slabs(0)->set_phi_end(-1); },
       "slab 0: phi_begin -1 is not below phi_end -1"},
      {[](fmp::v1::CSpace* c) { c->mutable_slabs(0)->set_phi_end(2); }, "slab 0: phi_end 2 is above phi_max 1"},
      {[](fmp::v1::CSpace* c) {
         auto* s = c->add_slabs();
         s->set_phi_begin(0.5);
         s->set_phi_end(0.9);
       },
       "slab 1: phi_begin 0.5 is below 1 (the end of slab 0): slabs must be ordered and not overlap"},
      {[](fmp::v1::CSpace* c) { c->mutable_slabs(0)->add_prisms(1); },
       "slab 0: prisms is 1, not an index into the 1 prisms"},
      {[](fmp::v1::CSpace* c) {
         auto* a = c->add_prism_adjacency();
         a->set_kind(fmp::v1::Adjacency::KIND_WITHIN_SLAB);
       },
       "prism_adjacency 0: prisms 0 and 0 share no side"},
  };
  for (const Case& c : cases) {
    fmp::v1::CSpace cs = SmallCSpace();
    c.edit(&cs);
    Thrown t = Throws([&] { ValidateCSpace(cs, "cs.pb"); });
    EXPECT_EQ(t.code, ExitCode::kDataError) << c.message;
    EXPECT_EQ(t.message, c.message);
  }
}

// A plan of one flat arc (Arc.KIND_FLAT: two flush contacts kept) on the C-edges of SmallCSpace.
fmp::v1::Plan FlatPlan() {
  fmp::v1::Plan plan;
  plan.set_flag(fmp::v1::PLAN_FLAG_GUARANTEED);
  plan.set_rho_mm_per_rad(10);
  plan.set_cspace_prisms(1);
  plan.set_cspace_items(1);
  plan.set_cspace_cedges(3);
  auto* a = plan.add_arcs();
  a->set_space(fmp::v1::PlanArc::SPACE_CONTACT);
  a->set_kind(fmp::v1::Arc::KIND_FLAT);
  *a->add_cedges() = SmallCSpace().cedges(0);
  *a->add_cedges() = SmallCSpace().cedges(1);
  a->add_flat_contacts(0);
  a->add_flat_contacts(1);
  return plan;
}

TEST(ValidatePlanTest, AFlatArcNamesTwoDifferentContactsInContactSpace) {
  EXPECT_EQ(Throws([] { ValidatePlan(FlatPlan(), "p.pb"); }).message, "");
  struct Case {
    std::function<void(fmp::v1::PlanArc*)> edit;
    std::string message;
  };
  const Case cases[] = {
      {[](fmp::v1::PlanArc* a) { a->mutable_flat_contacts()->RemoveLast(); },
       "arc 0: flat_contacts has 1 entries, expected 2"},
      {[](fmp::v1::PlanArc* a) { a->set_flat_contacts(1, 0); }, "arc 0: flat_contacts names contact 0 twice"},
      {[](fmp::v1::PlanArc* a) { a->set_space(fmp::v1::PlanArc::SPACE_FREE); },
       "arc 0: is flat but not in contact space"},
      {[](fmp::v1::PlanArc* a) { a->set_kind(fmp::v1::Arc::KIND_IN_CELL); },
       "arc 0: names flat_contacts but is not a flat arc"},
  };
  for (const Case& c : cases) {
    fmp::v1::Plan plan = FlatPlan();
    c.edit(plan.mutable_arcs(0));
    Thrown t = Throws([&] { ValidatePlan(plan, "p.pb"); });
    EXPECT_EQ(t.code, ExitCode::kDataError) << c.message;
    EXPECT_EQ(t.message, c.message);
  }
}

// The scan of the bytes (BinaryFieldsOk) against the parsed message's CheckFields: it passes what
// fmp writes, and refuses each kind of violation CheckFields names; and it is sound: bytes it
// passes never give a message CheckFields refuses (checked over single-byte changes of a cspace).
TEST(BinaryFieldsOkTest, AgreesWithCheckFields) {
  const fmp::v1::CSpace cs = SmallCSpace();
  const google::protobuf::Descriptor* type = cs.GetDescriptor();
  const std::string bytes = cs.SerializeAsString();
  EXPECT_TRUE(BinaryFieldsOk(type, bytes.data(), bytes.size()));
  auto refused = [&](const std::string& b) {
    fmp::v1::CSpace parsed;
    if (!parsed.ParseFromString(b)) return true;
    return Throws([&] { CheckFields(parsed, "cs.pb"); }).code != ExitCode::kOk;
  };
  // A non-finite double deep inside, an enum value the schema does not name, an unknown field, a
  // known field in another wire type (which the parser keeps as an unknown field).
  fmp::v1::CSpace nan = cs;
  nan.mutable_slabs(0)->set_phi_end(NAN);
  fmp::v1::CSpace bad_enum = cs;
  bad_enum.mutable_cedges(1)->set_kind(static_cast<fmp::v1::CEdge::Kind>(17));
  const std::string unknown = bytes + std::string("\x98\x06\x01", 3);  // field 99, varint 1
  const std::string mistyped = bytes + std::string("\x18\x05", 2);     // field 3 (a double) as a varint
  for (const std::string& b : {nan.SerializeAsString(), bad_enum.SerializeAsString(), unknown, mistyped}) {
    EXPECT_FALSE(BinaryFieldsOk(type, b.data(), b.size()));
    EXPECT_TRUE(refused(b));
  }
  // Soundness over every single-byte change (each byte replaced by 256 values).
  int passed = 0;
  for (size_t i = 0; i < bytes.size(); ++i)
    for (int v = 0; v < 256; ++v) {
      std::string b = bytes;
      b[i] = static_cast<char>(v);
      if (!BinaryFieldsOk(type, b.data(), b.size())) continue;
      ++passed;
      fmp::v1::CSpace parsed;
      if (!parsed.ParseFromString(b)) continue;
      ASSERT_EQ(Throws([&] { CheckFields(parsed, "cs.pb"); }).message, "") << "byte " << i << " = " << v;
    }
  EXPECT_GT(passed, 0);
}

// A Cc-graph on SmallCSpace's one item: its middle (mid-slab), two flat nodes at the slab's end
// phi = 1 joined by a flat arc, and the pair of flat nodes unjoined by an in-item arc.
fmp::v1::Graph SmallGraph() {
  fmp::v1::Graph graph;
  graph.set_rho_mm_per_rad(10);
  fmp::v1::SubGraph* g = graph.mutable_cc();
  auto node = [&](fmp::v1::Node::Kind kind, double phi) {
    auto* n = g->add_nodes();
    n->set_kind(kind);
    n->set_phi(phi);
    n->add_cells(0);
  };
  node(fmp::v1::Node::KIND_ITEM_MIDDLE, 0);
  node(fmp::v1::Node::KIND_FLAT_END, 1);
  node(fmp::v1::Node::KIND_FLAT_END, 1);
  auto* a = g->add_arcs();
  a->set_kind(fmp::v1::Arc::KIND_FLAT);
  a->set_from(1);
  a->set_to(2);
  a->add_flat_contacts(0);
  a->add_flat_contacts(1);
  auto* u = g->add_unjoined();
  u->set_a(1);
  u->set_b(2);
  return graph;
}

TEST(ValidateGraphTest, TheSmallGraphIsValidAndImpliesTwoInItemArcs) {
  const fmp::v1::Graph graph = SmallGraph();
  EXPECT_EQ(Throws([&] { ValidateGraph(graph, "g.pb"); }).message, "");
  EXPECT_EQ(Throws([&] { ValidateGraphFor(graph, "g.pb", SmallCSpace()); }).message, "");
  // Three nodes in item 0 imply three pairs, one unjoined; the flat arc is written.
  EXPECT_EQ(GraphArcCount(graph.cc()), 3);
  EXPECT_EQ(GraphArcCount(graph.cf()), 0);
}

// Each structural rule of graph.proto, broken once: the message names the place and the rule.
TEST(ValidateGraphTest, EachRuleBrokenOnceIsNamed) {
  struct Case {
    std::function<void(fmp::v1::Graph*)> edit;
    bool against_cspace;  // found by ValidateGraphFor (the cspace's cells), not by ValidateGraph
    std::string message;
  };
  const Case cases[] = {
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_nodes(0)->set_kind(fmp::v1::Node::KIND_SIDE_MIDDLE); }, false,
       "Cc node 0: is a KIND_SIDE_MIDDLE node in the Cc-graph"},
      {[](fmp::v1::Graph* g) { *g->mutable_cf()->add_nodes() = g->cc().nodes(0); }, false,
       "Cf node 0: is a KIND_ITEM_MIDDLE node in the Cf-graph"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_nodes(0)->add_cells(0); }, false,
       "Cc node 0: cells has 2 entries, expected 1"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_nodes(1)->add_cells(0); }, false,
       "Cc node 1: cells names cell 0 twice"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_arcs(0)->set_kind(fmp::v1::Arc::KIND_IN_CELL); }, false,
       "Cc arc 0: is a written KIND_IN_CELL arc (in-cell arcs follow from the nodes' cells)"},
      {[](fmp::v1::Graph* g) { *g->mutable_cf()->add_arcs() = g->cc().arcs(0); }, false,
       "Cf arc 0: is a KIND_FLAT arc outside the Cc-graph"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_arcs(0)->set_to(1); }, false,
       "Cc arc 0: joins node 1 to itself"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_arcs(0)->set_to(3); }, false,
       "Cc arc 0: to is 3, not an index into the 3 Cc nodes"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_arcs(0)->set_flat_contacts(1, 0); }, false,
       "Cc arc 0: flat_contacts names contact 0 twice"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_unjoined(0)->set_a(2); }, false,
       "Cc unjoined pair 0: a 2 is not below b 2"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_unjoined(0)->set_cell(1); }, false,
       "Cc unjoined pair 0: nodes 1 and 2 are not both in cell 1"},
      {[](fmp::v1::Graph* g) { *g->mutable_cc()->add_unjoined() = g->cc().unjoined(0); }, false,
       "Cc unjoined pair 1: is not after the pair before it (increasing cell, a, b)"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_nodes(0)->set_cells(0, 1); }, true,
       "Cc node 0: cells is 1, not an index into the 1 items of the cspace"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_nodes(2)->set_phi(0.5); }, true,
       "Cc node 2: phi 0.5 is not an end of cell 0's slab [-1, 1]"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_arcs(0)->set_flat_contacts(1, 7); }, true,
       "Cc arc 0: flat_contacts is 7, not an index into the 3 contacts of the cspace"},
      {[](fmp::v1::Graph* g) { g->mutable_cc()->mutable_arcs(0)->set_cell(1); }, true,
       "Cc arc 0: cell is 1, not an index into the 1 items of the cspace"},
      {[](fmp::v1::Graph* g) {
         g->mutable_cc()->mutable_arcs(0)->set_kind(fmp::v1::Arc::KIND_ALONG_CEDGE);
         g->mutable_cc()->mutable_arcs(0)->clear_flat_contacts();
       },
       true, "Cc arc 0: runs along C-edge 0, but node 1 is not a node on it"},
      {[](fmp::v1::Graph* g) {
         auto* n = g->mutable_cc()->mutable_nodes(0);
         n->set_kind(fmp::v1::Node::KIND_CEDGE_SHARED);
         n->set_cedge(2);
         n->add_cells(1);
       },
       true, "Cc node 0: cells is 1, not an index into the 1 items of the cspace"},
  };
  for (const Case& c : cases) {
    fmp::v1::Graph graph = SmallGraph();
    c.edit(&graph);
    const Thrown local = Throws([&] { ValidateGraph(graph, "g.pb"); });
    if (!c.against_cspace) {
      EXPECT_EQ(local.code, ExitCode::kDataError) << c.message;
      EXPECT_EQ(local.message, c.message);
      continue;
    }
    EXPECT_EQ(local.message, "") << c.message;
    const Thrown t = Throws([&] { ValidateGraphFor(graph, "g.pb", SmallCSpace()); });
    EXPECT_EQ(t.code, ExitCode::kDataError) << c.message;
    EXPECT_EQ(t.message, c.message);
  }
}

// A C-edge node lies on an end of each of its items: graph/index.h derives its coordinate from it.
TEST(ValidateGraphTest, ACEdgeNodeIsOnAnEndOfItsItem) {
  fmp::v1::Graph graph = SmallGraph();
  auto* n = graph.mutable_cc()->mutable_nodes(0);
  n->set_kind(fmp::v1::Node::KIND_CEDGE_SHARED);
  n->set_cedge(2);
  n->add_cells(0);
  // Two cells of one node must differ; with cell 0 twice the local check refuses it first.
  EXPECT_EQ(Throws([&] { ValidateGraph(graph, "g.pb"); }).message, "Cc node 0: cells names cell 0 twice");
  fmp::v1::CSpace cs = SmallCSpace();
  *cs.add_items() = cs.items(0);
  cs.mutable_slabs(0)->add_items(1);
  n->set_cells(1, 1);
  EXPECT_EQ(Throws([&] { ValidateGraph(graph, "g.pb"); }).message, "");
  EXPECT_EQ(Throws([&] { ValidateGraphFor(graph, "g.pb", cs); }).message,
            "Cc node 0: C-edge 2 is not an end of item 0");
  n->set_cedge(1);
  EXPECT_EQ(Throws([&] { ValidateGraphFor(graph, "g.pb", cs); }).message, "");
}

}  // namespace
}  // namespace fmp::io
