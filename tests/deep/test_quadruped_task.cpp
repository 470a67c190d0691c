// Tests of the quadruped tasks (deep/envs/quadruped.cpp).
#include <gtest/gtest.h>

#include "maxinfo/deep/envs/quadruped.hpp"
