// The one compiled instance of the two-body integrator (see the end of integrator.h).
#include "contactcal/experiments/integrator.h"

namespace contactcal {

template class TwoBodySystem<double>;

}  // namespace contactcal
