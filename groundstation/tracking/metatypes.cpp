#include "tracking/metatypes.h"

namespace vireo::gstracking {

void register_tracking_metatypes() {
  qRegisterMetaType<vireo::protocol::SelectTemplate>("vireo::protocol::SelectTemplate");
}

}  // namespace vireo::gstracking
