#include "io/validate.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>
#include <google/protobuf/unknown_field_set.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "common/error.h"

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

namespace {

bool FiniteNumber(double v) { return std::isfinite(v); }

template <typename T>
bool AllOf(const Message& m, const FieldDescriptor* f, bool (*ok)(T)) {
  for (T v : m.GetReflection()->GetRepeatedFieldRef<T>(m, f))
    if (!ok(v)) return false;
  return true;
}

// Whether msg and its sub-messages pass CheckFields, without naming anything: one pass over the
// fields each message type declares, no string built, nothing copied (the named walk below runs
// only to describe a violation found here).
bool FieldsOk(const Message& m) {
  const auto* refl = m.GetReflection();
  if (!refl->GetUnknownFields(m).empty()) return false;
  const auto* d = m.GetDescriptor();
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const bool repeated = f->is_repeated();
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        if (repeated ? !AllOf<double>(m, f, FiniteNumber) : !std::isfinite(refl->GetDouble(m, f))) return false;
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        if (repeated ? !AllOf<float>(m, f, [](float v) { return std::isfinite(v); })
                     : !std::isfinite(refl->GetFloat(m, f)))
          return false;
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        const auto* type = f->enum_type();
        if (!repeated) {
          if (!type->FindValueByNumber(refl->GetEnumValue(m, f))) return false;
          break;
        }
        const int n = refl->FieldSize(m, f);
        for (int i = 0; i < n; ++i)
          if (!type->FindValueByNumber(refl->GetRepeatedEnumValue(m, f, i))) return false;
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE: {
        if (!repeated) {
          if (refl->HasField(m, f) && !FieldsOk(refl->GetMessage(m, f))) return false;
          break;
        }
        const int n = refl->FieldSize(m, f);
        for (int i = 0; i < n; ++i)
          if (!FieldsOk(refl->GetRepeatedMessage(m, f, i))) return false;
        break;
      }
      default:
        break;
    }
  }
  return true;
}

}  // namespace

void CheckFields(const Message& msg, const std::string& path) {
  if (FieldsOk(msg)) return;
  Visitor visit = [&](const Message& m, const FieldDescriptor* f, int index, const std::string& name) {
    if (IsNumber(f)) {
      double v = NumberOf(m, f, index);
      if (!std::isfinite(v)) internal::Violation(path, "", "field '" + name + "' is " + Num(v) + "; numbers must be finite");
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
  throw std::logic_error("CheckFields: the named walk found nothing where the check found a violation");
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
  CheckFields(msg, path);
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
