#include "io/validate.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/unknown_field_set.h>

#include <cmath>
#include <functional>
#include <vector>

#include "common/error.h"
#include "io/task.h"

namespace fmp::io {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

namespace internal {

void Violation(const std::string& path, const std::string& where, const std::string& what) {
  throw Error(ExitCode::kDataError, path, where.empty() ? what : where + ": " + what);
}

void CheckIndex(const std::string& path, const std::string& where, const std::string& field,
                long index, int size, const std::string& of, bool allow_none) {
  if (allow_none && index == -1) return;
  if (index < 0 || index >= size)
    Violation(path, where,
              field + " is " + std::to_string(index) + ", not an index into the " + std::to_string(size) + " " +
                  of + (allow_none ? " (or -1)" : ""));
}

void CheckCount(const std::string& path, const std::string& where, const std::string& field,
                int count, int expected) {
  if (count != expected)
    Violation(path, where,
              field + " has " + std::to_string(count) + " entries, expected " + std::to_string(expected));
}

void CheckCellPoint(const std::string& path, const std::string& where, const std::string& field,
                    const fmp::v1::CellPoint& p, bool prism) {
  auto in_unit = [](double v) { return v >= -kCellPointSlack && v <= 1 + kCellPointSlack; };
  if (!in_unit(p.alpha())) Violation(path, where, field + ".alpha is " + Num(p.alpha()) + ", not in [0, 1]");
  if (!in_unit(p.beta())) Violation(path, where, field + ".beta is " + Num(p.beta()) + ", not in [0, 1]");
  if (prism && !(p.alpha() + p.beta() <= 1 + kCellPointSlack))
    Violation(path, where,
              field + ".alpha + beta is " + Num(p.alpha() + p.beta()) + ", above 1 (outside its prism)");
}

void CheckConfiguration(const std::string& path, const std::string& where, const std::string& field,
                        const fmp::v1::Configuration& c) {
  // field "": the fields x, y and phi of the message itself (a graph node).
  const std::string prefix = field.empty() ? "" : field + ".";
  for (const auto& [v, name] : {std::pair{c.x(), "x"}, std::pair{c.y(), "y"}})
    if (!(std::fabs(v) <= kMaxCoordinateMm))
      Violation(path, where,
                prefix + name + " is " + Num(v) + " mm, outside [" + Num(-kMaxCoordinateMm) + ", " +
                    Num(kMaxCoordinateMm) + "] mm (the range of a task's coordinates)");
  if (!(std::fabs(c.phi_rad()) <= kMaxConfigurationPhiRad))
    Violation(path, where, prefix + (field.empty() ? "phi" : "phi_rad") + " is " + Num(c.phi_rad()) +
                               ", not an orientation of a task");
}

void CheckArcEnds(const std::string& path, const std::string& where, bool prism, const fmp::v1::CellPoint& from_at,
                  const fmp::v1::CellPoint& to_at, const fmp::v1::Configuration& from,
                  const fmp::v1::Configuration& to) {
  CheckCellPoint(path, where, "from_at", from_at, prism);
  CheckCellPoint(path, where, "to_at", to_at, prism);
  CheckConfiguration(path, where, "from", from);
  CheckConfiguration(path, where, "to", to);
}

void CheckCEdgeFields(const std::string& path, const std::string& where,
                      const google::protobuf::RepeatedPtrField<fmp::v1::CEdge>& cedges) {
  for (int k = 0; k < cedges.size(); ++k) {
    const fmp::v1::CEdge& e = cedges.Get(k);
    const std::string edge = where + ": cedges[" + std::to_string(k) + "]";
    if (e.kind() == fmp::v1::CEdge::KIND_UNSPECIFIED) Violation(path, edge, "kind is unspecified");
    if (e.contact_a() < 0 || e.contact_b() < 0) Violation(path, edge, "names a negative contact");
  }
}

void CheckNonNegative(const std::string& path, const std::string& where, const std::string& field, double value) {
  if (!(value >= 0)) Violation(path, where, field + " is " + Num(value) + ", not >= 0");
}

}  // namespace internal

namespace {

// Visits every set field of msg and its sub-messages, depth first, with its path
// ("slabs[3].phi_end"); index is -1 for a singular field. visit returns false to stop.
using Visitor = std::function<bool(const Message& msg, const FieldDescriptor* f, int index,
                                   const std::string& name)>;

bool Walk(const Message& msg, const std::string& prefix, const Visitor& visit,
          const std::function<bool(const Message&, const std::string&)>& on_message) {
  if (!on_message(msg, prefix)) return false;
  const auto* refl = msg.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  refl->ListFields(msg, &fields);
  for (const FieldDescriptor* f : fields) {
    std::string name = prefix.empty() ? f->name() : prefix + "." + f->name();
    int n = f->is_repeated() ? refl->FieldSize(msg, f) : 1;
    for (int i = 0; i < n; ++i) {
      std::string item = f->is_repeated() ? name + "[" + std::to_string(i) + "]" : name;
      int index = f->is_repeated() ? i : -1;
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
        const Message& sub = index < 0 ? refl->GetMessage(msg, f) : refl->GetRepeatedMessage(msg, f, i);
        if (!Walk(sub, item, visit, on_message)) return false;
      } else if (!visit(msg, f, index, item)) {
        return false;
      }
    }
  }
  return true;
}

// The number of a double or float field (singular: index -1); NaN-free fields return 0.
double NumberOf(const Message& msg, const FieldDescriptor* f, int index) {
  const auto* refl = msg.GetReflection();
  if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE)
    return index < 0 ? refl->GetDouble(msg, f) : refl->GetRepeatedDouble(msg, f, index);
  return index < 0 ? refl->GetFloat(msg, f) : refl->GetRepeatedFloat(msg, f, index);
}

bool IsNumber(const FieldDescriptor* f) {
  return f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE || f->cpp_type() == FieldDescriptor::CPPTYPE_FLOAT;
}

const auto kAnyMessage = [](const Message&, const std::string&) { return true; };

}  // namespace

void CheckFields(const Message& msg, const std::string& path, double max_magnitude) {
  Visitor visit = [&](const Message& m, const FieldDescriptor* f, int index, const std::string& name) {
    if (IsNumber(f)) {
      double v = NumberOf(m, f, index);
      if (!std::isfinite(v)) internal::Violation(path, "", "field '" + name + "' is " + Num(v) + "; numbers must be finite");
      if (std::fabs(v) > max_magnitude)
        internal::Violation(path, "", "field '" + name + "' is " + Num(v) + "; no number of an artefact exceeds " +
                                          Num(max_magnitude) + " in magnitude");
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_ENUM) {
      const auto* refl = m.GetReflection();
      int v = index < 0 ? refl->GetEnumValue(m, f) : refl->GetRepeatedEnumValue(m, f, index);
      if (!f->enum_type()->FindValueByNumber(v))
        internal::Violation(path, "", "field '" + name + "' is " + std::to_string(v) + ", not a value of " +
                                          f->enum_type()->full_name());
    }
    return true;
  };
  auto no_unknown = [&](const Message& m, const std::string& name) {
    const auto& unknown = m.GetReflection()->GetUnknownFields(m);
    if (!unknown.empty())
      internal::Violation(path, "",
                          "field number " + std::to_string(unknown.field(0).number()) + " of " +
                              (name.empty() ? m.GetTypeName() : "'" + name + "'") +
                              " is unknown to this build (unknown fields are refused in every format)");
    return true;
  };
  Walk(msg, "", visit, no_unknown);
}

std::string FirstNonFinite(const Message& msg) {
  std::string found;
  Visitor visit = [&](const Message& m, const FieldDescriptor* f, int index, const std::string& name) {
    if (!IsNumber(f)) return true;
    double v = NumberOf(m, f, index);
    if (std::isfinite(v)) return true;
    found = name + " = " + Num(v);
    return false;
  };
  Walk(msg, "", visit, kAnyMessage);
  return found;
}

void ValidateArtefact(fmp::v1::ArtefactKind kind, const Message& msg, const std::string& path) {
  CheckFields(msg, path, kind == fmp::v1::ARTEFACT_KIND_TASK ? INFINITY : kMaxArtefactMagnitude);
  if (kind == fmp::v1::ARTEFACT_KIND_CSPACE) {
    if (const auto* cspace = dynamic_cast<const fmp::v1::CSpace*>(&msg)) ValidateCSpace(*cspace, path);
  } else if (kind == fmp::v1::ARTEFACT_KIND_GRAPH) {
    if (const auto* graph = dynamic_cast<const fmp::v1::Graph*>(&msg)) ValidateGraph(*graph, path);
  } else if (kind == fmp::v1::ARTEFACT_KIND_PLAN) {
    if (const auto* plan = dynamic_cast<const fmp::v1::Plan*>(&msg)) ValidatePlan(*plan, path);
  } else if (kind == fmp::v1::ARTEFACT_KIND_COMMANDS) {
    if (const auto* c = dynamic_cast<const fmp::v1::Commands*>(&msg)) ValidateCommands(*c, path);
  } else if (kind == fmp::v1::ARTEFACT_KIND_TRACE) {
    if (const auto* t = dynamic_cast<const fmp::v1::Trace*>(&msg)) ValidateTrace(*t, path);
  }
  // A task: io::ValidateTask checks it. Later kinds add their validator here.
}

}  // namespace fmp::io
