#include "io/validate.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>
#include <google/protobuf/unknown_field_set.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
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

void CheckIndex(const std::string& path, const std::string& where, const std::string& field, long index, int size,
                const std::string& of, bool allow_none) {
  if (allow_none && index == -1) return;
  if (index < 0 || index >= size)
    Violation(path, where,
              field + " is " + std::to_string(index) + ", not an index into the " + std::to_string(size) + " " + of +
                  (allow_none ? " (or -1)" : ""));
}

void CheckCount(const std::string& path, const std::string& where, const std::string& field, int count, int expected) {
  if (count != expected)
    Violation(path, where, field + " has " + std::to_string(count) + " entries, expected " + std::to_string(expected));
}

void CheckCellPoint(const std::string& path, const std::string& where, const std::string& field,
                    const fmp::v1::CellPoint& p, bool prism) {
  auto in_unit = [](double v) { return v >= -kCellPointSlack && v <= 1 + kCellPointSlack; };
  if (!in_unit(p.alpha())) Violation(path, where, field + ".alpha is " + Num(p.alpha()) + ", not in [0, 1]");
  if (!in_unit(p.beta())) Violation(path, where, field + ".beta is " + Num(p.beta()) + ", not in [0, 1]");
  if (prism && !(p.alpha() + p.beta() <= 1 + kCellPointSlack))
    Violation(path, where, field + ".alpha + beta is " + Num(p.alpha() + p.beta()) + ", above 1 (outside its prism)");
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
    Violation(
        path, where,
        prefix + (field.empty() ? "phi" : "phi_rad") + " is " + Num(c.phi_rad()) + ", not an orientation of a task");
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
using Visitor = std::function<bool(const Message& msg, const FieldDescriptor* f, int index, const std::string& name)>;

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

// Finite and within max_magnitude (kMaxArtefactMagnitude, or no bound for a task).
bool InRange(double v, double max_magnitude) { return std::isfinite(v) && std::fabs(v) <= max_magnitude; }

template <typename T>
bool AllInRange(const Message& m, const FieldDescriptor* f, double max_magnitude) {
  for (T v : m.GetReflection()->GetRepeatedFieldRef<T>(m, f))
    if (!InRange(v, max_magnitude)) return false;
  return true;
}

// Whether msg and its sub-messages pass CheckFields, without naming anything: one pass over the
// fields each message type declares, no string built, nothing copied (the named walk below runs
// only to describe a violation found here).
bool FieldsOk(const Message& m, double max_magnitude) {
  const auto* refl = m.GetReflection();
  if (!refl->GetUnknownFields(m).empty()) return false;
  const auto* d = m.GetDescriptor();
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const bool repeated = f->is_repeated();
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        if (repeated ? !AllInRange<double>(m, f, max_magnitude) : !InRange(refl->GetDouble(m, f), max_magnitude))
          return false;
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        if (repeated ? !AllInRange<float>(m, f, max_magnitude) : !InRange(refl->GetFloat(m, f), max_magnitude))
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
          if (refl->HasField(m, f) && !FieldsOk(refl->GetMessage(m, f), max_magnitude)) return false;
          break;
        }
        const int n = refl->FieldSize(m, f);
        for (int i = 0; i < n; ++i)
          if (!FieldsOk(refl->GetRepeatedMessage(m, f, i), max_magnitude)) return false;
        break;
      }
      default:
        break;
    }
  }
  return true;
}

}  // namespace

namespace {

// The binary scan of BinaryFieldsOk: each message type's fields by number, with the check its values
// need, built once per scan for the types reachable from the top one.
struct EnumPlan {
  const google::protobuf::EnumDescriptor* type = nullptr;
  int min = 0;
  std::vector<bool> valid;  // value - min, for a range of at most kDenseEnum values; else ask type
  bool Valid(int v) const {
    if (valid.empty()) return type->FindValueByNumber(v) != nullptr;
    return v >= min && v - int64_t{min} < static_cast<int64_t>(valid.size()) && valid[v - min];
  }
};
constexpr int kDenseEnum = 4096;

struct MessagePlan;
struct FieldPlan {
  enum class Check : uint8_t { kNone, kDouble, kFloat, kEnum, kMessage };
  bool known = false;
  bool packable = false;  // a repeated numeric field: packed (wire type 2) or one by one
  int wire = -1;          // the wire type of one value
  Check check = Check::kNone;
  const MessagePlan* sub = nullptr;
  const EnumPlan* en = nullptr;
};
struct MessagePlan {
  std::vector<FieldPlan> by_number;
};

class Plans {
 public:
  const MessagePlan* Of(const google::protobuf::Descriptor* d) {
    auto it = messages_.find(d);
    if (it != messages_.end()) return it->second.get();
    auto& plan = messages_[d];
    plan = std::make_unique<MessagePlan>();
    MessagePlan* out = plan.get();
    int max = 0;
    for (int k = 0; k < d->field_count(); ++k) max = std::max(max, d->field(k)->number());
    if (max > (1 << 16)) return nullptr;  // sparse numbering: not planned (the reflection check runs)
    out->by_number.resize(max + 1);
    for (int k = 0; k < d->field_count(); ++k) {
      const FieldDescriptor* f = d->field(k);
      FieldPlan fp;
      fp.known = true;
      switch (f->type()) {
        case FieldDescriptor::TYPE_DOUBLE:
          fp.wire = 1;
          fp.check = FieldPlan::Check::kDouble;
          break;
        case FieldDescriptor::TYPE_FIXED64:
        case FieldDescriptor::TYPE_SFIXED64:
          fp.wire = 1;
          break;
        case FieldDescriptor::TYPE_FLOAT:
          fp.wire = 5;
          fp.check = FieldPlan::Check::kFloat;
          break;
        case FieldDescriptor::TYPE_FIXED32:
        case FieldDescriptor::TYPE_SFIXED32:
          fp.wire = 5;
          break;
        case FieldDescriptor::TYPE_ENUM:
          fp.wire = 0;
          fp.check = FieldPlan::Check::kEnum;
          fp.en = Enum(f->enum_type());
          break;
        case FieldDescriptor::TYPE_STRING:
        case FieldDescriptor::TYPE_BYTES:
          fp.wire = 2;
          break;
        case FieldDescriptor::TYPE_MESSAGE:
          fp.wire = 2;
          fp.check = FieldPlan::Check::kMessage;
          fp.sub = Of(f->message_type());
          if (!fp.sub) return nullptr;
          break;
        case FieldDescriptor::TYPE_GROUP:
          return nullptr;
        default:
          fp.wire = 0;
          break;  // the varint types
      }
      fp.packable = f->is_repeated() && fp.wire != 2;
      out->by_number[f->number()] = fp;
    }
    return out;
  }

 private:
  const EnumPlan* Enum(const google::protobuf::EnumDescriptor* e) {
    auto& plan = enums_[e];
    if (plan) return plan.get();
    plan = std::make_unique<EnumPlan>();
    plan->type = e;
    int lo = 0, hi = 0;
    for (int k = 0; k < e->value_count(); ++k) {
      lo = k == 0 ? e->value(k)->number() : std::min(lo, e->value(k)->number());
      hi = k == 0 ? e->value(k)->number() : std::max(hi, e->value(k)->number());
    }
    if (int64_t{hi} - lo < kDenseEnum) {
      plan->min = lo;
      plan->valid.assign(hi - lo + 1, false);
      for (int k = 0; k < e->value_count(); ++k) plan->valid[e->value(k)->number() - lo] = true;
    }
    return plan.get();
  }
  std::map<const google::protobuf::Descriptor*, std::unique_ptr<MessagePlan>> messages_;
  std::map<const google::protobuf::EnumDescriptor*, std::unique_ptr<EnumPlan>> enums_;
};

bool ReadVarint(const uint8_t*& p, const uint8_t* end, uint64_t* v) {
  uint64_t out = 0;
  for (int shift = 0; shift < 64 && p < end; shift += 7) {
    const uint8_t b = *p++;
    out |= uint64_t(b & 0x7f) << shift;
    if (!(b & 0x80)) {
      *v = out;
      return true;
    }
  }
  return false;
}

bool FiniteBits(const uint8_t* p, int size, double max_magnitude) {
  if (size == 8) {
    double v;
    std::memcpy(&v, p, 8);
    return InRange(v, max_magnitude);
  }
  float v;
  std::memcpy(&v, p, 4);
  return InRange(v, max_magnitude);
}

bool ScanMessage(const MessagePlan& plan, const uint8_t* p, const uint8_t* end, double max_magnitude) {
  using Check = FieldPlan::Check;
  while (p < end) {
    uint64_t tag;
    if (!ReadVarint(p, end, &tag)) return false;
    const uint64_t number = tag >> 3;
    const int wire = static_cast<int>(tag & 7);
    if (number == 0 || number >= plan.by_number.size() || !plan.by_number[number].known) return false;
    const FieldPlan& f = plan.by_number[number];
    if (wire == f.wire) {
      switch (wire) {
        case 0: {
          uint64_t v;
          if (!ReadVarint(p, end, &v)) return false;
          if (f.check == Check::kEnum && !f.en->Valid(static_cast<int32_t>(v))) return false;
          break;
        }
        case 1:
        case 5: {
          const int size = wire == 1 ? 8 : 4;
          if (end - p < size) return false;
          if ((f.check == Check::kDouble || f.check == Check::kFloat) && !FiniteBits(p, size, max_magnitude))
            return false;
          p += size;
          break;
        }
        case 2: {
          uint64_t length;
          if (!ReadVarint(p, end, &length) || length > static_cast<uint64_t>(end - p)) return false;
          if (f.check == Check::kMessage && !ScanMessage(*f.sub, p, p + length, max_magnitude)) return false;
          p += length;
          break;
        }
        default:
          return false;
      }
      continue;
    }
    if (wire != 2 || !f.packable) return false;  // a wire type the parser keeps as an unknown field
    uint64_t length;
    if (!ReadVarint(p, end, &length) || length > static_cast<uint64_t>(end - p)) return false;
    const uint8_t* q = p;
    p += length;
    if (f.wire == 0) {
      while (q < p) {
        uint64_t v;
        if (!ReadVarint(q, p, &v)) return false;
        if (f.check == Check::kEnum && !f.en->Valid(static_cast<int32_t>(v))) return false;
      }
      continue;
    }
    const int size = f.wire == 1 ? 8 : 4;
    if (length % size != 0) return false;
    if (f.check == Check::kDouble || f.check == Check::kFloat)
      for (; q < p; q += size)
        if (!FiniteBits(q, size, max_magnitude)) return false;
  }
  return p == end;
}

}  // namespace

bool BinaryFieldsOk(const google::protobuf::Descriptor* type, const char* data, size_t size, double max_magnitude) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  Plans plans;
  const MessagePlan* plan = plans.Of(type);
  if (!plan) return false;
  const uint8_t* p = reinterpret_cast<const uint8_t*>(data);
  return ScanMessage(*plan, p, p + size, max_magnitude);
#else
  return false;  // the wire format's numbers are little-endian: the reflection check runs
#endif
}

void CheckFields(const Message& msg, const std::string& path, double max_magnitude) {
  if (FieldsOk(msg, max_magnitude)) return;
  Visitor visit = [&](const Message& m, const FieldDescriptor* f, int index, const std::string& name) {
    if (IsNumber(f)) {
      double v = NumberOf(m, f, index);
      if (!std::isfinite(v))
        internal::Violation(path, "", "field '" + name + "' is " + Num(v) + "; numbers must be finite");
      if (std::fabs(v) > max_magnitude)
        internal::Violation(path, "",
                            "field '" + name + "' is " + Num(v) + "; no number of an artefact exceeds " +
                                Num(max_magnitude) + " in magnitude");
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_ENUM) {
      const auto* refl = m.GetReflection();
      int v = index < 0 ? refl->GetEnumValue(m, f) : refl->GetRepeatedEnumValue(m, f, index);
      if (!f->enum_type()->FindValueByNumber(v))
        internal::Violation(
            path, "",
            "field '" + name + "' is " + std::to_string(v) + ", not a value of " + f->enum_type()->full_name());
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

void ValidateArtefact(fmp::v1::ArtefactKind kind, const Message& msg, const std::string& path, bool fields_checked) {
  if (!fields_checked) CheckFields(msg, path, MaxMagnitudeOf(kind));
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
