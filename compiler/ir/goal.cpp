// The typed goal IR: making, instantiating and printing goal nodes (goal.h).
#include "ir/goal.h"

#include <algorithm>

namespace gapps {

namespace {

constexpr const char* kFormName[kGoalFormCount] = {"do", "ach", "maint", "and", "or", "not", "if", "prio", "prio-and"};

// The depth and tree size of a list term, one child at a time (as
// TermArena::finish counts them).
struct TermShape {
  int depth = 1;
  uint32_t size = 1;
  void add(int d, uint32_t s) {
    depth = std::max(depth, d + 1);
    size = static_cast<uint32_t>(std::min<uint64_t>(uint64_t{size} + s, uint64_t{1} << 31));
  }
};

}  // namespace

const char* goalFormName(GoalForm f) { return kFormName[static_cast<size_t>(f)]; }

std::optional<GoalForm> goalFormOf(const std::string& name) {
  for (size_t i = 0; i < std::size(kFormName); ++i)
    if (name == kFormName[i]) return static_cast<GoalForm>(i);
  return std::nullopt;
}

const Goal* GoalArena::finish(Goal&& g, const Goal* const* kids, size_t n, TermArena& terms) {
  if (g.isAchMaint()) {  // the term is the goal, checked when it was built
    g.ground = g.term->ground;
    g.depth = g.term->depth;
    g.treeSize = g.term->treeSize;
    g.kids = nullptr;
    g.nkids = 0;
    return nodes_.make(g);
  }
  TermShape shape;
  shape.add(1, 1);  // the head symbol
  g.ground = true;
  if (g.form == GoalForm::Do) shape.add(1, 1);  // the field index
  if (g.term) {
    shape.add(g.term->depth, g.term->treeSize);
    g.ground = g.term->ground;
  }
  for (size_t i = 0; i < n; ++i) {
    shape.add(kids[i]->depth, kids[i]->treeSize);
    g.ground = g.ground && kids[i]->ground;
  }
  g.depth = shape.depth;
  g.treeSize = shape.size;
  g.kids = kids_.copy(kids, n);
  g.nkids = static_cast<uint32_t>(n);
  terms.checkBuilt(g.depth, g.treeSize);
  return nodes_.make(g);
}

const Goal* GoalArena::doGoal(uint32_t field, const Term* value, Loc loc, TermArena& terms) {
  Goal g;
  g.form = GoalForm::Do;
  g.field = field;
  g.term = value;
  g.loc = loc;
  return finish(std::move(g), nullptr, 0, terms);
}

const Goal* GoalArena::achGoal(bool maint, const Term* goal, TermArena& terms) {
  Goal g;
  g.form = maint ? GoalForm::Maint : GoalForm::Ach;
  g.term = goal;
  g.loc = goal->loc;
  return finish(std::move(g), nullptr, 0, terms);
}

const Goal* GoalArena::ifGoal(const Term* cond, const Goal* then, const Goal* els, Loc loc, TermArena& terms) {
  Goal g;
  g.form = GoalForm::If;
  g.term = cond;
  g.loc = loc;
  const Goal* kids[2] = {then, els};
  return finish(std::move(g), kids, els ? 2 : 1, terms);
}

const Goal* GoalArena::node(GoalForm f, const Goal* const* kids, size_t n, Loc loc, TermArena& terms) {
  Goal g;
  g.form = f;
  g.loc = loc;
  return finish(std::move(g), kids, n, terms);
}

// The terms are instantiated in the order they are written, the node's own
// (a do's value, an if's condition) before its children's, as the goal's term
// was: the growth checks stop at the same place.
const Goal* GoalArena::instantiate(const Goal* g, int base, Env env, TermArena& terms) {
  if (g->ground) return g;
  Goal n = *g;
  if (g->term) n.term = terms.instantiateResolved(g->term, base, env);
  const size_t at = scratch_.size();
  for (const Goal* k : *g) {
    const Goal* r = instantiate(k, base, env, terms);
    scratch_.push_back(r);
  }
  const Goal* out = finish(std::move(n), scratch_.data() + at, g->nkids, terms);
  scratch_.resize(at);
  return out;
}

const Goal* GoalArena::negate(const Goal* g, TermArena& terms) {
  auto neg = [&](const Goal* x) { return node(GoalForm::Not, {x}, x->loc, terms); };
  switch (g->form) {
    case GoalForm::Do:
    case GoalForm::Prio:
    case GoalForm::PrioAnd: return nullptr;
    case GoalForm::Not: return g->kids[0];
    case GoalForm::And: {
      const Goal* a = neg(g->kids[0]);
      const Goal* b = neg(g->kids[1]);
      return node(GoalForm::Or, {a, b}, g->loc, terms);
    }
    case GoalForm::Or: {
      const Goal* acc = neg(g->kids[0]);
      for (size_t i = 1; i < g->nkids; ++i) acc = node(GoalForm::And, {acc, neg(g->kids[i])}, g->loc, terms);
      return acc;
    }
    case GoalForm::If: {
      const Goal* a = neg(g->thenGoal());
      const Goal* b = g->elseGoal() ? neg(g->elseGoal()) : nullptr;
      return ifGoal(g->term, a, b, g->loc, terms);
    }
    case GoalForm::Ach:
    case GoalForm::Maint: {
      const bool maint = g->form == GoalForm::Maint;
      const Term* p = g->pattern();
      // (not P)'s head has the goal's location, as when goals were terms
      const Term* np = (p->head() == "not" && p->size() == 2) ? p->kids[1]
                                                              : terms.list({terms.sym("not", g->loc), p}, p->loc);
      const Term* t = terms.list({terms.sym(maint ? "ach" : "maint", g->term->kids[0]->loc), np, g->args()}, g->loc);
      return achGoal(!maint, t, terms);
    }
  }
  return nullptr;
}

// ---- text -------------------------------------------------------------------

namespace {

// Appends g's text to out; stops once out is longer than `limit`, so that what
// it holds then is the first `limit` bytes or more of the whole text.
void print(const Goal* g, bool user, std::string& out, size_t limit, const std::vector<std::string>* fields) {
  if (out.size() > limit) return;
  const char* name = goalFormName(g->form);
  switch (g->form) {
    case GoalForm::Ach:
    case GoalForm::Maint:
      if (user && g->term->size() == 3 && g->args()->size() == 0)
        out += std::string("(") + name + " " + toString(g->pattern(), limit) + ")";
      else
        out += toString(g->term, limit);
      return;
    case GoalForm::Do:
      out += "(do " + (fields && g->field < fields->size() ? (*fields)[g->field] : toString(i128{g->field})) + " " +
             toString(g->term, limit) + ")";
      return;
    case GoalForm::If:
      out += "(if " + toString(g->term, limit);
      user = false;  // an if prints as its term
      break;
    default: out += std::string("(") + name; break;
  }
  for (const Goal* k : *g) {
    if (out.size() > limit) break;
    out += ' ';
    print(k, user, out, limit, fields);
  }
  out += ')';
}

}  // namespace

std::string toString(const Goal* g, size_t limit) {
  std::string s;
  print(g, false, s, limit, nullptr);
  return s;
}

std::string goalText(const Goal* g, size_t limit, const std::vector<std::string>* fieldNames) {
  std::string s;
  print(g, true, s, limit, fieldNames);
  return s;
}

}  // namespace gapps
