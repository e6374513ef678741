// Unit tests of the typed goal IR (compiler/ir/goal.h): the tree the front end
// builds for each goal form, with its locations; instantiation sharing ground
// subtrees; negation of each form; the texts goals print as in messages.
#include "ir/goal.h"

#include <algorithm>

#include "test_util.h"

using namespace gapps;
using namespace gapps::testing;

namespace {

const std::string kProgram =
    "(declare-inputs (x (int 8)) (p bool))\n"
    "(declare-action-vector (a int) (b int))\n"
    "(defgoalr (ach (g ?v)) (and (do a ?v) (ach h) (do b 1)))\n"
    "(defgoalr (ach h) (if p (do b 7)))\n"
    "(top-goal (or (not (ach (g 1))) (if p (maint h [x 2]) (prio (do a 3) (do a 4))) (prio-and (ach h) (do b 5))))\n";

// The line and column (1-based) of the first `needle` in kProgram.
std::pair<int, int> where(const std::string& needle) {
  size_t at = kProgram.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  size_t lineStart = kProgram.rfind('\n', at);
  lineStart = lineStart == std::string::npos ? 0 : lineStart + 1;
  int line = 1 + static_cast<int>(std::count(kProgram.begin(), kProgram.begin() + static_cast<long>(at), '\n'));
  return {line, static_cast<int>(at - lineStart) + 1};
}

std::pair<int, int> at(const Goal* g) { return {g->loc.line, g->loc.col}; }

class GoalTest : public ::testing::Test {
protected:
  void SetUp() override {
    c = compile(kProgram);
    ASSERT_TRUE(c->module && c->module->topGoal) << c->diags.render();
    top = c->module->topGoal;
    ASSERT_EQ(c->module->rules.size(), 2u);
    gBody = c->module->rules[0].body;
    hBody = c->module->rules[1].body;
  }
  std::unique_ptr<Compilation> c;
  const Goal* top = nullptr;
  const Goal* gBody = nullptr;  // (and (and (do a ?v) (ach h)) (do b 1))
  const Goal* hBody = nullptr;  // (if p (do b 7))
  GoalArena arena;
};

TEST_F(GoalTest, FrontEndBuildsEachForm) {
  ASSERT_EQ(top->form, GoalForm::Or);
  EXPECT_EQ(at(top), where("(or"));
  ASSERT_EQ(top->nkids, 3u);
  EXPECT_TRUE(top->ground);

  const Goal* neg = (*top)[0];
  ASSERT_EQ(neg->form, GoalForm::Not);
  ASSERT_EQ(neg->nkids, 1u);
  EXPECT_EQ(at(neg), where("(not"));
  const Goal* ach = (*neg)[0];
  ASSERT_EQ(ach->form, GoalForm::Ach);
  EXPECT_EQ(at(ach), where("(ach (g 1))"));
  EXPECT_EQ(toString(ach->term), "(ach (g 1) [])");  // the goal stays the term
  EXPECT_EQ(toString(ach->pattern()), "(g 1)");
  EXPECT_EQ(ach->args()->size(), 0u);

  const Goal* cond = (*top)[1];
  ASSERT_EQ(cond->form, GoalForm::If);
  EXPECT_EQ(at(cond), where("(if p (maint"));
  EXPECT_EQ(toString(cond->term), "p");
  const Goal* maint = cond->thenGoal();
  ASSERT_EQ(maint->form, GoalForm::Maint);
  EXPECT_EQ(at(maint), where("(maint"));
  EXPECT_EQ(toString(maint->args()), "[x 2]");
  const Goal* prio = cond->elseGoal();
  ASSERT_TRUE(prio);
  ASSERT_EQ(prio->form, GoalForm::Prio);
  ASSERT_EQ(prio->nkids, 2u);
  EXPECT_EQ(at(prio), where("(prio (do"));
  const Goal* d = (*prio)[1];
  ASSERT_EQ(d->form, GoalForm::Do);
  EXPECT_EQ(d->field, 0u);
  EXPECT_EQ(toString(d->term), "4");
  EXPECT_EQ(at(d), where("(do a 4)"));

  const Goal* pa = (*top)[2];
  ASSERT_EQ(pa->form, GoalForm::PrioAnd);
  ASSERT_EQ(pa->nkids, 2u);
  EXPECT_EQ(at(pa), where("(prio-and"));
  EXPECT_EQ((*pa)[1]->field, 1u);

  ASSERT_EQ(hBody->form, GoalForm::If);
  EXPECT_EQ(hBody->nkids, 1u);
  EXPECT_EQ(hBody->elseGoal(), nullptr);
}

TEST_F(GoalTest, NaryAndFoldsLeft) {
  // (and A B C) is (and (and A B) C), both at the and's location
  ASSERT_EQ(gBody->form, GoalForm::And);
  ASSERT_EQ(gBody->nkids, 2u);
  const Goal* inner = (*gBody)[0];
  ASSERT_EQ(inner->form, GoalForm::And);
  EXPECT_EQ(at(gBody), where("(and"));
  EXPECT_EQ(at(inner), where("(and"));
  EXPECT_EQ((*inner)[0]->form, GoalForm::Do);
  EXPECT_EQ((*inner)[1]->form, GoalForm::Ach);
  EXPECT_EQ((*gBody)[1]->form, GoalForm::Do);
  EXPECT_FALSE(gBody->ground);
  EXPECT_FALSE(inner->ground);
  EXPECT_TRUE((*inner)[1]->ground);
  EXPECT_TRUE((*gBody)[1]->ground);
  // (and G) and (or G) are G; (prio G) keeps its prio.
  auto one = compile("(declare-action-vector (a int)) (top-goal (and (do a 1)))");
  EXPECT_EQ(one->module->topGoal->form, GoalForm::Do);
  auto alone = compile("(declare-action-vector (a int)) (top-goal (or (do a 1)))");
  EXPECT_EQ(alone->module->topGoal->form, GoalForm::Do);
  auto prio = compile("(declare-action-vector (a int)) (top-goal (prio (do a 1)))");
  EXPECT_EQ(prio->module->topGoal->form, GoalForm::Prio);
  EXPECT_EQ(prio->module->topGoal->nkids, 1u);
}

TEST_F(GoalTest, DepthAndSizeAreThoseOfTheTerm) {
  // (do 1 1) and (ach h []): 4 nodes, 2 deep; an and: itself, its head, both
  const Goal* d = (*gBody)[1];
  EXPECT_EQ(d->depth, 2);
  EXPECT_EQ(d->treeSize, 4u);
  const Goal* inner = (*gBody)[0];
  EXPECT_EQ((*inner)[1]->depth, 2);
  EXPECT_EQ((*inner)[1]->treeSize, 4u);
  EXPECT_EQ(inner->depth, 3);
  EXPECT_EQ(inner->treeSize, 1u + 1u + 4u + 4u);
  EXPECT_EQ(gBody->depth, 4);
  EXPECT_EQ(gBody->treeSize, 1u + 1u + inner->treeSize + 4u);
}

TEST_F(GoalTest, InstantiateSharesGroundSubtrees) {
  TermArena& terms = c->terms;
  const GoalRule& r = c->module->rules[0];
  int base = terms.freshVars(r.nvars);
  Env env = terms.bind(nullptr, base, terms.integer(9, Loc{}));
  const Goal* g = arena.instantiate(gBody, base, env, terms);
  ASSERT_NE(g, gBody);
  EXPECT_TRUE(g->ground);
  EXPECT_EQ(toString(g), "(and (and (do 0 9) (ach h [])) (do 1 1))");
  EXPECT_EQ((*g)[1], (*gBody)[1]);                  // (do b 1): the same node
  EXPECT_EQ((*(*g)[0])[1], (*(*gBody)[0])[1]);      // (ach h): the same node
  EXPECT_NE((*g)[0], (*gBody)[0]);                  // the spine holding ?v is rebuilt
  EXPECT_EQ(at(g), at(gBody));
  EXPECT_EQ(at((*(*g)[0])[0]), at((*(*gBody)[0])[0]));
  // Without bindings: only renamed.
  const Goal* renamed = arena.instantiate(gBody, base, nullptr, terms);
  EXPECT_FALSE(renamed->ground);
  const Term* v = (*(*renamed)[0])[0]->term;
  ASSERT_EQ(v->kind, TermKind::Var);
  EXPECT_EQ(v->var, base);
  // A ground goal is its own instance.
  EXPECT_EQ(arena.instantiate(top, base, env, terms), top);
}

TEST_F(GoalTest, NegateEachForm) {
  TermArena& terms = c->terms;
  const Goal* notAch = (*top)[0];
  const Goal* ach = (*notAch)[0];
  // (not (not G)) = G
  EXPECT_EQ(arena.negate(notAch, terms), ach);
  // ach P = maint (not P), and back; the double not cancels
  const Goal* m = arena.negate(ach, terms);
  ASSERT_EQ(m->form, GoalForm::Maint);
  EXPECT_EQ(toString(m->term), "(maint (not (g 1)) [])");
  EXPECT_EQ(at(m), at(ach));
  const Goal* back = arena.negate(m, terms);
  EXPECT_EQ(back->form, GoalForm::Ach);
  EXPECT_EQ(toString(back->term), "(ach (g 1) [])");
  // The Rex arguments are kept.
  EXPECT_EQ(toString(arena.negate((*top)[1]->thenGoal(), terms)->term), "(ach (not h) [x 2])");
  // (not (if c A B)) = (if c (not A) (not B)), the same condition
  const Goal* i = arena.negate((*top)[1], terms);
  ASSERT_EQ(i->form, GoalForm::If);
  EXPECT_EQ(i->term, (*top)[1]->term);
  EXPECT_EQ(toString(i), "(if p (not (maint h [x 2])) (not (prio (do 0 3) (do 0 4))))");
  EXPECT_EQ(at(i->thenGoal()), at((*top)[1]->thenGoal()));
  const Goal* i1 = arena.negate(hBody, terms);
  EXPECT_EQ(toString(i1), "(if p (not (do 1 7)))");
  EXPECT_EQ(i1->elseGoal(), nullptr);
  // De Morgan: (not (and A B)) = (or (not A) (not B))
  const Goal* o = arena.negate(gBody, terms);
  ASSERT_EQ(o->form, GoalForm::Or);
  ASSERT_EQ(o->nkids, 2u);
  EXPECT_EQ(at(o), at(gBody));
  EXPECT_EQ((*o)[0]->form, GoalForm::Not);
  EXPECT_EQ((*(*o)[0])[0], (*gBody)[0]);
  EXPECT_EQ(at((*o)[1]), at((*gBody)[1]));
  // (not (or A B C)) = (and (and (not A) (not B)) (not C)), at the or's location
  const Goal* a = arena.negate(top, terms);
  ASSERT_EQ(a->form, GoalForm::And);
  ASSERT_EQ((*a)[0]->form, GoalForm::And);
  EXPECT_EQ(at(a), at(top));
  EXPECT_EQ(at((*a)[0]), at(top));
  EXPECT_EQ((*(*a)[1])[0], (*top)[2]);
  EXPECT_EQ((*(*(*a)[0])[0])[0], notAch);
  // No negation: do is the empty program; prio and prio-and are an error (the reducer's)
  EXPECT_EQ(arena.negate((*gBody)[1], terms), nullptr);
  EXPECT_EQ(arena.negate((*top)[1]->elseGoal(), terms), nullptr);
  EXPECT_EQ(arena.negate((*top)[2], terms), nullptr);
  std::string err = reduceErr("(declare-action-vector (a int)) (top-goal (not (prio (do a 1))))");
  EXPECT_NE(err.find("'not' cannot be applied to 'prio': negate its goals instead"), std::string::npos) << err;
}

TEST_F(GoalTest, TextsAsTheUserWroteThem) {
  // goalText: (ach P) without Rex arguments, through and/or/not/prio/prio-and;
  // an if or a do prints as its term.
  EXPECT_EQ(goalText(top),
            "(or (not (ach (g 1))) (if p (maint h [x 2]) (prio (do 0 3) (do 0 4))) (prio-and (ach h) (do 1 5)))");
  EXPECT_EQ(toString(top),
            "(or (not (ach (g 1) [])) (if p (maint h [x 2]) (prio (do 0 3) (do 0 4))) (prio-and (ach h []) (do 1 5)))");
  // A limit keeps the first `limit` bytes and more.
  std::string whole = goalText(top);
  std::string cut = goalText(top, 20);
  EXPECT_GT(cut.size(), 20u);
  EXPECT_EQ(cut.substr(0, 21), whole.substr(0, 21));
  EXPECT_EQ(goalFormName(GoalForm::PrioAnd), std::string("prio-and"));
  EXPECT_EQ(goalFormOf("maint"), GoalForm::Maint);
  EXPECT_FALSE(goalFormOf("%empty").has_value());
}

}  // namespace
