#include "link/metatypes.h"

namespace vireo::gslink {

void register_link_metatypes() {
  qRegisterMetaType<vireo::gslink::LinkSnapshot>("vireo::gslink::LinkSnapshot");
  qRegisterMetaType<vireo::gslink::CommandReport>("vireo::gslink::CommandReport");
  qRegisterMetaType<vireo::protocol::AgentHealth>("vireo::protocol::AgentHealth");
}

}  // namespace vireo::gslink
