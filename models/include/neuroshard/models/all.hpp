#pragma once
// Everything needed to declare and run a network in C++.
#include "neuroshard/core/partition.hpp"
#include "neuroshard/core/simulator.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/expected_drive.hpp"
#include "neuroshard/models/lif_cond.hpp"
#include "neuroshard/models/lif_cond_adaptive.hpp"
#include "neuroshard/models/lif_curr.hpp"
#include "neuroshard/models/poisson_source.hpp"
#include "neuroshard/models/spike_list_source.hpp"
#include "neuroshard/models/trace_stdp.hpp"
#include "neuroshard/models/weight_matrix.hpp"
#include "neuroshard/models/weight_normalisation.hpp"
