// The text of goal terms: see goal_text.h.
#include "reduce/goal_text.h"

namespace gapps::reduction {

GoalTexts::GoalTexts(TermArena& terms, std::vector<std::string> fieldNames) : fieldNames_(std::move(fieldNames)) {
  for (size_t i = 0; i < kGoalFormCount; ++i) formNames_[i] = terms.intern(goalFormName(static_cast<GoalForm>(i)));
}

std::string GoalTexts::goalText(const Term* g, size_t limit) const {
  if (g->kind != TermKind::List) return toString(g, limit);
  const std::string& h = g->head();
  const std::optional<GoalForm> f = headForm(g);
  if ((f == GoalForm::Ach || f == GoalForm::Maint) && g->size() == 3 && g->kids[2]->size() == 0)
    return "(" + h + " " + toString(g->kids[1], limit) + ")";
  if (f == GoalForm::And || f == GoalForm::Or || f == GoalForm::Not || f == GoalForm::Prio ||
      f == GoalForm::PrioAnd) {
    std::string s = "(" + h;
    for (size_t i = 1; i < g->size() && s.size() <= limit; ++i) s += " " + goalText(g->kids[i], limit);
    return s + ")";
  }
  return toString(g, limit);
}

namespace {

std::string cut(std::string s) {
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

std::string atomText(const Term* t) {
  while (t->isList() && t->size() > 0) t = t->kids[0];
  if (t->kind == TermKind::Int) return toString(t->ival);
  return t->name ? *t->name : std::string();
}

}  // namespace

std::string GoalTexts::shortText(const Term* g) const { return cut(goalText(g, 121)); }
std::string GoalTexts::shortText(const Goal* g) const { return cut(gapps::goalText(g, 121, &fieldNames_)); }

std::string GoalTexts::goalHead(const Term* g) const {
  const std::optional<GoalForm> f = headForm(g);
  if ((f == GoalForm::Ach || f == GoalForm::Maint) && g->size() > 1) return g->head() + "_" + atomText(g->kids[1]);
  if (f == GoalForm::And && g->size() > 1) {
    std::string s;
    for (size_t i = 1; i < g->size(); ++i) s += (i > 1 ? "_and_" : "") + goalHead(g->kids[i]);
    return s;
  }
  return atomText(g);
}

}  // namespace gapps::reduction
