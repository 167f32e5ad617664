// TermFields' structural edits: switching between a layout and explicit terms, a term's shape,
// adding and removing terms, the selection; and what they emit. See term_fields.h.
#include "tuning/term_fields.h"

#include <QComboBox>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "fuzzy/layout.h"
#include "fuzzy/terms.h"

namespace vireo::gstuning {
namespace {

// A centre and half-width of a term, to carry its place over to another shape.
std::pair<double, double> place_of(const fuzzy::Term& t, double min, double max) {
  const auto& p = t.params;
  auto place = [&](double centre, double half) {
    return std::pair{centre, half > 0.0 && std::isfinite(half) ? half : (max - min) / 10.0};
  };
  if (static_cast<int>(p.size()) != fuzzy::param_count(t.shape)) return place((min + max) / 2, 0);
  switch (t.shape) {
    case fuzzy::Shape::triangle:
      return place(p[1], (p[2] - p[0]) / 2.0);
    case fuzzy::Shape::trapezoid:
      return place((p[1] + p[2]) / 2.0, (p[3] - p[0]) / 2.0);
    case fuzzy::Shape::gaussian:
    case fuzzy::Shape::bell:
      return place(p[0], 2.0 * p[1]);
    case fuzzy::Shape::sigmoid:
      return place(p[0], 4.0 / std::abs(p[1]));
    case fuzzy::Shape::singleton:
      return place(p[0], 0.0);
  }
  return place((min + max) / 2, 0);
}

// The term as `shape` over about the same place, so a new shape starts where the old one was.
std::vector<double> params_as(fuzzy::Shape shape, double c, double h) {
  switch (shape) {
    case fuzzy::Shape::triangle:
      return {c - h, c, c + h};
    case fuzzy::Shape::trapezoid:
      return {c - h, c - h / 2.0, c + h / 2.0, c + h};
    case fuzzy::Shape::gaussian:
      return {c, h / 2.0};
    case fuzzy::Shape::bell:
      return {c, h / 2.0, 2.0};
    case fuzzy::Shape::sigmoid:
      return {c, 4.0 / h};
    case fuzzy::Shape::singleton:
      return {c};
  }
  return {};
}

// `base` without its trailing digits, numbered from `first` until no term has the name.
std::string unique_name(const std::vector<fuzzy::Term>& terms, std::string base, int first) {
  const std::size_t end = base.find_last_not_of("0123456789");
  base.resize(end == std::string::npos ? 0 : end + 1);
  if (base.empty()) base.push_back('T');  // not = "T": GCC 12 warns falsely (-Wrestrict)
  for (int n = first;; ++n) {
    std::string name = base;
    name.append(std::to_string(n));
    if (std::none_of(terms.begin(), terms.end(), [&](const auto& t) { return t.name == name; })) {
      return name;
    }
  }
}

bool can_expand(const fuzzy::Variable& v) {
  return v.layout && std::isfinite(v.min) && std::isfinite(v.max) && v.min < v.max &&
         fuzzy::validate_layout(*v.layout, "").empty();
}

}  // namespace

void TermFields::setTermShape(int index) {
  if (selected_ < 0 || selected_ >= static_cast<int>(variable_.terms.size())) return;
  fuzzy::Variable v = variable_;
  fuzzy::Term& t = v.terms[selected_];
  const auto shape = static_cast<fuzzy::Shape>(term_shape_->itemData(index).toInt());
  if (shape == t.shape) return;
  const auto [centre, half] = place_of(t, v.min, v.max);
  t.shape = shape;
  t.params = params_as(shape, centre, half);
  commit(std::move(v));
}

void TermFields::commit(fuzzy::Variable v) {
  variable_ = std::move(v);
  refresh();
  const fuzzy::Variable copy = variable_;  // a handler may setVariable() while we emit
  emit edited(copy);
}

void TermFields::switchMode(int index) {
  const bool to_explicit = index == 1;
  if (to_explicit == !variable_.layout) return;
  fuzzy::Variable v = variable_;
  if (to_explicit) {
    if (!can_expand(v)) {  // nothing to expand: stay, the validator names the layout's fault
      refresh();
      return;
    }
    v.terms = fuzzy::terms_of(v);
    v.layout.reset();
  } else {
    const int n = static_cast<int>(v.terms.size());
    fuzzy::Layout l;
    l.count = n >= 3 && n % 2 == 1 ? n : 7;
    if (n == l.count) {
      for (const auto& t : v.terms) l.names.push_back(t.name);
      if (l.names == fuzzy::default_term_names(l.count)) l.names.clear();  // the file stays short
    }
    v.terms.clear();
    v.layout = std::move(l);
  }
  const int before = selected_;
  selected_ = v.terms.empty() ? -1 : std::clamp(selected_, 0, static_cast<int>(v.terms.size()) - 1);
  commit(std::move(v));
  if (selected_ != before) emit termSelected(selected_);
}

void TermFields::pickTerm(int index) {
  if (index == selected_) return;
  selected_ = index;
  refresh();
  emit termSelected(index);
}

void TermFields::moveSelection(int index) {
  if (selected_ != index) {  // edited()'s handler gave us back the variable and its old selection
    selected_ = index;
    refresh();
  }
  emit termSelected(index);
}

void TermFields::addTerm() {
  fuzzy::Variable v = variable_;
  if (v.layout) return;
  const bool has_term = selected_ >= 0 && selected_ < static_cast<int>(v.terms.size());
  fuzzy::Term t;
  if (has_term) {
    t = v.terms[selected_];
    t.name = unique_name(v.terms, t.name, 2);
  } else {
    t.name = unique_name(v.terms, "T", 1);
    t.params = {v.min, (v.min + v.max) / 2.0, v.max};
  }
  const int at = has_term ? selected_ + 1 : static_cast<int>(v.terms.size());
  v.terms.insert(v.terms.begin() + at, std::move(t));
  selected_ = at;
  commit(std::move(v));
  moveSelection(at);
}

void TermFields::removeTerm() {
  if (selected_ < 0 || selected_ >= static_cast<int>(variable_.terms.size())) return;
  fuzzy::Variable v = variable_;
  v.terms.erase(v.terms.begin() + selected_);
  const int next = std::min(selected_, static_cast<int>(v.terms.size()) - 1);
  selected_ = next;
  commit(std::move(v));
  moveSelection(next);
}

}  // namespace vireo::gstuning
