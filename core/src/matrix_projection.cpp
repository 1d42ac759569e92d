// The static-weight projection compiled once, with the library's flags (the header declares this
// instantiation extern, so users' programs call this code rather than compiling their own).
#include "neuroshard/core/matrix_projection.hpp"

namespace neuroshard {

template class MatrixProjection<StaticWeights>;

}  // namespace neuroshard
