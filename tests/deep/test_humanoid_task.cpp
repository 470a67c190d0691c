// Tests of the humanoid tasks (deep/envs/humanoid.cpp).
#include <gtest/gtest.h>

#include "maxinfo/deep/envs/humanoid.hpp"
