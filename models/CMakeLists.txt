neuroshard_library(models
  SOURCES src/connectivity.cpp src/expected_drive.cpp src/weight_normalisation.cpp
  PUBLIC_DEPENDS neuroshard::core Eigen3::Eigen)
