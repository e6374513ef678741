#include <gtest/gtest.h>
#include "compile.h"
TEST(Smoke, Compiles) {
  auto c = gapps::compileText("t.gapps", "(declare-action-vector (a int)) (top-goal (do a 1))", {});
  EXPECT_TRUE(c->ok()) << c->diags.render();
}
