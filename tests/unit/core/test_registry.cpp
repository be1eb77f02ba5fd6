// Requirement: every registered type is listed with a schema; describe prints defaults, units,
// ranges and docs; a type cannot be registered twice.
#include <gtest/gtest.h>

#include "core/registry.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

TEST(Registry, BuiltinsCoverTheKindsTheFoundationProvides) {
  Kernel k = test::make_kernel();
  const Registry& r = k.registry();
  EXPECT_NE(r.find(Kind::material, "isotropic"), nullptr);
  EXPECT_NE(r.find(Kind::solver, "cholmod"), nullptr);
  EXPECT_NE(r.find(Kind::solver, "umfpack"), nullptr);
  EXPECT_NE(r.find(Kind::solver, "cg"), nullptr);
  EXPECT_NE(r.find(Kind::constraint, "clamp"), nullptr);
  EXPECT_NE(r.find(Kind::load, "point_force"), nullptr);
  for (const TypeInfo* t : r.all()) {
    EXPECT_FALSE(t->summary.empty()) << t->name;
    EXPECT_FALSE(t->plugin.empty()) << t->name;
    for (const auto& p : t->schema.params) EXPECT_FALSE(p.doc.empty()) << t->name << "." << p.name;
  }
}

TEST(Registry, DescribeShowsDefaultsUnitsAndRanges) {
  Kernel k = test::make_kernel();
  const std::string d = describe(*k.registry().find(Kind::material, "isotropic"));
  EXPECT_NE(d.find("youngs_modulus (real, stress"), std::string::npos) << d;
  EXPECT_NE(d.find("required"), std::string::npos) << d;
  EXPECT_NE(d.find("range (-1, 0.5)"), std::string::npos) << d;
  const std::string s = describe(*k.registry().find(Kind::solver, "umfpack"));
  EXPECT_NE(s.find("default saddle_point"), std::string::npos) << s;
  EXPECT_NE(s.find("one of {saddle_point, eliminate}"), std::string::npos) << s;
}

TEST(Registry, DuplicateRegistrationIsRejected) {
  Registry r;
  r.add(Kind::body, "x", "a body", Schema{}, nullptr);
  EXPECT_THROW(r.add(Kind::body, "x", "again", Schema{}, nullptr), std::logic_error);
  EXPECT_NO_THROW(r.add(Kind::load, "x", "same name, other kind", Schema{}, nullptr));
  EXPECT_EQ(r.find_any("x").size(), 2u);
}
