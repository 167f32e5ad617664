// The agent built without the simulator (VIREO_WITH_SIM=OFF): `--source sim` is refused.
#include "runtime/simulator_source.h"

namespace vireo::runtime {

base::Result<SourcePump::Factory, std::string> simulator_source(const AgentOptions&) {
  return std::string(
      "--source sim: this vireo-agent was built without the simulator (VIREO_WITH_SIM=OFF); "
      "use --source dataset:DIR, v4l2:/dev/videoN or video:FILE");
}

}  // namespace vireo::runtime
