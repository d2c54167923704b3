#include "io/summary.h"

#include <cstdio>
#include <sstream>

#include "cspace.pb.h"
#include "graph.pb.h"
#include "io/artefact.h"
#include "io/validate.h"
#include "plan.pb.h"
#include "task.pb.h"

namespace fmp::io {
namespace {

std::string F(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  if (std::string(buf).find_first_not_of("-0.") == std::string::npos) std::snprintf(buf, sizeof buf, fmt, 0.0);
  return buf;
}

void CSpaceSummary(const fmp::v1::CSpace& cs, std::ostringstream& out) {
  out << "slabs: " << cs.slabs_size() << "\nprisms: " << cs.prisms_size() << "\nitems: " << cs.items_size()
      << "\ncedges: " << cs.cedges_size() << "\ncontacts: " << cs.contacts_size()
      << "\nprism_adjacency: " << cs.prism_adjacency_size() << "\nitem_adjacency: " << cs.item_adjacency_size() << "\n";
  for (const auto& c : cs.critical())
    out << "critical: " << F("%.9f", c.phi()) << " " << fmp::v1::CriticalKind_Name(c.kind()) << "\n";
}

void GraphSummary(const fmp::v1::Graph& g, std::ostringstream& out) {
  out << "cf_nodes: " << g.cf().nodes_size() << "\ncf_arcs: " << GraphArcCount(g.cf())
      << "\ncc_nodes: " << g.cc().nodes_size() << "\ncc_arcs: " << GraphArcCount(g.cc()) << "\n";
}

void PlanSummary(const fmp::v1::Plan& p, std::ostringstream& out) {
  out << "flag: " << fmp::v1::PlanFlag_Name(p.flag()) << "\n";
  if (!p.explanation().empty()) out << "explanation: " << p.explanation() << "\n";
  out << "cost_mm: " << F("%.6f", p.cost()) << "\narcs: " << p.arcs_size() << "\n";
  for (int k = 0; k < p.arcs_size(); ++k) {
    const auto& a = p.arcs(k);
    out << "arc " << k << ": " << fmp::v1::PlanArc::Space_Name(a.space()) << " cell " << a.cell() << " graph_arc "
        << a.graph_arc() << " cost " << F("%.6f", a.cost()) << " to (" << F("%.6f", a.to().x()) << ", "
        << F("%.6f", a.to().y()) << ", " << F("%.9f", a.to().phi_rad()) << ") " << fmp::v1::ArcLabel_Name(a.label())
        << "\n";
  }
  out << "cf_nodes:";
  for (int n : p.cf_nodes()) out << " " << n;
  out << "\n";
}

}  // namespace

std::string Summary(fmp::v1::ArtefactKind kind, const google::protobuf::Message& msg) {
  std::ostringstream out;
  out << "kind: " << KindName(kind) << "\n";
  switch (kind) {
    case fmp::v1::ARTEFACT_KIND_TASK: {
      const auto& t = static_cast<const fmp::v1::Task&>(msg);
      out << "name: " << t.name() << "\nstatic_objects: " << t.static_objects_size()
          << "\nmanipulated_vertices: " << t.manipulated_object().vertices_size() << "\n";
      break;
    }
    case fmp::v1::ARTEFACT_KIND_CSPACE:
      CSpaceSummary(static_cast<const fmp::v1::CSpace&>(msg), out);
      break;
    case fmp::v1::ARTEFACT_KIND_GRAPH:
      GraphSummary(static_cast<const fmp::v1::Graph&>(msg), out);
      break;
    case fmp::v1::ARTEFACT_KIND_PLAN:
      PlanSummary(static_cast<const fmp::v1::Plan&>(msg), out);
      break;
    default:
      out << "(no summary for this kind)\n";
  }
  return out.str();
}

}  // namespace fmp::io
