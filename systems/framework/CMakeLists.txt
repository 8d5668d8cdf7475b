forcesync_library(forcesync_framework DEPS Eigen3::Eigen)
