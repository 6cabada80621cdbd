// The exact zero-order hold the FDI predicts with: the plant's own (supervisor_free), not a copy.
#pragma once

#include "supervisor_free/zero_order_hold.h"

namespace fdi {

using fdir::supervisor_free::DiscretizeZeroOrderHold;
using fdir::supervisor_free::ZeroOrderHold;

}  // namespace fdi
