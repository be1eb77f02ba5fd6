#include <gtest/gtest.h>

#include "core/params.hpp"

TEST(Params, EditDistance) { EXPECT_EQ(peribeam::edit_distance("kitten", "sitting"), 3u); }
