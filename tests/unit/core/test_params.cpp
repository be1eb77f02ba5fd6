// Requirement: typo suggestions pick the nearest valid name, and only plausible ones.
#include <gtest/gtest.h>

#include "core/params.hpp"

using namespace peribeam;

TEST(Params, EditDistanceCountsInsertionsDeletionsSubstitutions) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
}

TEST(Params, NearestSuggestsOnlyPlausibleTypos) {
  const std::vector<std::string> keys{"youngs_modulus", "poisson_ratio"};
  EXPECT_EQ(nearest("youngs_modulos", keys), "youngs_modulus");
  EXPECT_EQ(nearest("poison_ratio", keys), "poisson_ratio");
  EXPECT_EQ(nearest("density", keys), "");
}

TEST(Params, AccessorsRejectWrongTypes) {
  ParamSet p;
  p.values["a"] = 1.5;
  p.values["n"] = 3L;
  EXPECT_DOUBLE_EQ(p.real("a"), 1.5);
  EXPECT_DOUBLE_EQ(p.real("n"), 3.0);  // integers read as reals
  EXPECT_THROW(p.integer("a"), InputError);
  EXPECT_THROW(p.string("missing"), InputError);
}
