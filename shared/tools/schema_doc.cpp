#include "schema_doc.h"

#include <sstream>
#include <type_traits>

#include "protocol/codec.h"
#include "protocol/wire.h"

namespace vireo::tools {
namespace {

using namespace vireo::protocol;

template <class T>
struct TypeName;
template <>
struct TypeName<std::uint8_t> {
  static constexpr const char* v = "u8";
};
template <>
struct TypeName<std::uint16_t> {
  static constexpr const char* v = "u16";
};
template <>
struct TypeName<std::uint32_t> {
  static constexpr const char* v = "u32";
};
template <>
struct TypeName<std::uint64_t> {
  static constexpr const char* v = "u64";
};
template <>
struct TypeName<std::int64_t> {
  static constexpr const char* v = "i64";
};
template <>
struct TypeName<float> {
  static constexpr const char* v = "f32";
};

// Collects one table row per field; nested structs are listed after their parent.
class DocVisitor {
 public:
  explicit DocVisitor(std::ostringstream& os) : os_(os) {}

  template <class T>
  void operator()(const char* name, T&& field, const char* unit, const char* what) {
    os_ << "| `" << name << "` | " << type(field) << " | " << (*unit ? unit : "") << " | " << what
        << " |\n";
  }

 private:
  template <Scalar T>
  static std::string type(const T&) {
    return TypeName<T>::v;
  }
  template <class E>
  requires std::is_enum_v<E>
  static std::string type(const E&) {
    return std::string("enum ") + TypeName<std::underlying_type_t<E>>::v;
  }
  static std::string type(const Bounded<std::string>& b) {
    return "string (u16 length, ≤ " + std::to_string(b.bound) + " B)";
  }
  static std::string type(const Bounded<std::vector<std::uint8_t>>& b) {
    return "bytes (u16 length, ≤ " + std::to_string(b.bound) + " B)";
  }
  template <Visitable T>
  static std::string type(const Bounded<std::vector<T>>& b) {
    return "list of " + struct_name<T>() + " (u16 count, ≤ " + std::to_string(b.bound) + ")";
  }
  template <Visitable T>
  static std::string type(const T&) {
    return struct_name<T>();
  }
  template <class T>
  static std::string struct_name();

  std::ostringstream& os_;
};

template <class T>
const char* name_of();
template <>
const char* name_of<Heartbeat>() {
  return "Heartbeat";
}
template <>
const char* name_of<AgentHealth>() {
  return "AgentHealth";
}
template <>
const char* name_of<Command>() {
  return "Command";
}
template <>
const char* name_of<CommandAck>() {
  return "CommandAck";
}
template <>
const char* name_of<Chunk>() {
  return "Chunk";
}
template <>
const char* name_of<LoopStat>() {
  return "LoopStat";
}
template <>
const char* name_of<ReasonCount>() {
  return "ReasonCount";
}
template <>
const char* name_of<LinkCounters>() {
  return "LinkCounters";
}
template <>
const char* name_of<SetHealthRate>() {
  return "SetHealthRate";
}

template <>
const char* name_of<VehicleState>() {
  return "VehicleState";
}
template <>
const char* name_of<CameraDesc>() {
  return "CameraDesc";
}
template <>
const char* name_of<SetThumbnails>() {
  return "SetThumbnails";
}
template <>
const char* name_of<ControllerStatus>() {
  return "ControllerStatus";
}
template <>
const char* name_of<RecordingStatus>() {
  return "RecordingStatus";
}
template <>
const char* name_of<SetController>() {
  return "SetController";
}
template <>
const char* name_of<RollbackController>() {
  return "RollbackController";
}
template <>
const char* name_of<StateEstimate>() {
  return "StateEstimate";
}
template <>
const char* name_of<ThumbnailInfo>() {
  return "ThumbnailInfo";
}

template <>
const char* name_of<TrackingState>() {
  return "TrackingState";
}
template <>
const char* name_of<PixelPoint>() {
  return "PixelPoint";
}
template <>
const char* name_of<AttitudeEstimate>() {
  return "AttitudeEstimate";
}
template <>
const char* name_of<StereoEstimate>() {
  return "StereoEstimate";
}
template <>
const char* name_of<SelectTemplate>() {
  return "SelectTemplate";
}
template <>
const char* name_of<SetHeadingControl>() {
  return "SetHeadingControl";
}
template <>
const char* name_of<GetController>() {
  return "GetController";
}
template <>
const char* name_of<HeldVersion>() {
  return "HeldVersion";
}
template <>
const char* name_of<ControllerFileInfo>() {
  return "ControllerFileInfo";
}
template <>
const char* name_of<ProbationStatus>() {
  return "ProbationStatus";
}

template <class T>
std::string DocVisitor::struct_name() {
  return name_of<T>();
}

template <class T>
void table(std::ostringstream& os, const char* heading) {
  T value{};
  os << "### " << name_of<T>() << heading
     << "\n\n| field | type | unit | meaning |\n|---|---|---|---|\n";
  DocVisitor v(os);
  value.visit(v);
  os << "\n";
}

template <class T>
void message(std::ostringstream& os) {
  const std::string heading =
      " (type " + std::to_string(static_cast<int>(T::kType)) + ", `" + to_string(T::kType) + "`)";
  table<T>(os, heading.c_str());
}

}  // namespace

std::string schema_markdown() {
  std::ostringstream os;
  os << "## Messages (protocol version " << int{kProtocolVersion} << ")\n\n"
     << "All integers little-endian; fields in the order listed, no padding.\n\n";
  message<Heartbeat>(os);
  message<AgentHealth>(os);
  message<Command>(os);
  message<CommandAck>(os);
  message<Chunk>(os);
  message<VehicleState>(os);
  message<TrackingState>(os);
  message<AttitudeEstimate>(os);
  message<StereoEstimate>(os);
  message<RecordingStatus>(os);
  message<ProbationStatus>(os);
  os << "## Nested structures\n\n";
  table<LinkCounters>(os, "");
  table<LoopStat>(os, "");
  table<ReasonCount>(os, "");
  table<StateEstimate>(os, "");
  table<CameraDesc>(os, "");
  table<ControllerStatus>(os, "");
  table<SetHealthRate>(os, " (body of command `set_health_rate`)");
  table<SetThumbnails>(os, " (body of command `set_thumbnails`; also in AgentHealth)");
  table<SetController>(os, " (body of command `set_controller`)");
  table<RollbackController>(os, " (body of command `rollback_controller`)");
  table<GetController>(os, " (body of command `get_controller`)");
  table<HeldVersion>(os, "");
  table<ControllerFileInfo>(os,
                            " (start of a `controller_file` transfer; the file's bytes follow)");
  table<PixelPoint>(os, "");
  table<SelectTemplate>(os, " (body of command `select_template`)");
  table<SetHeadingControl>(os, " (body of command `set_heading_control`)");
  table<ThumbnailInfo>(os, " (start of a `thumbnail_jpeg` transfer; the JPEG follows)");
  os << "## Drop reasons\n\n| code | name |\n|---|---|\n";
  for (int r = 1; r <= kDropReasonCount; ++r) {
    os << "| " << r << " | `" << to_string(static_cast<DropReason>(r)) << "` |\n";
  }
  return os.str();
}

}  // namespace vireo::tools
