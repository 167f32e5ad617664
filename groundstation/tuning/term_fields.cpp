#include "tuning/term_fields.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStackedWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <string>

#include "fuzzy/layout.h"
#include "fuzzy/terms.h"
#include "fuzzy/validate.h"

namespace vireo::gstuning {
namespace {

constexpr double kFieldLimit = 1e9;  // what a spin box may hold; the validator judges the rest

// Whether the spin box shows something other than `stored` rounded to its decimals: leaving a
// field untouched must not round the exact value away.
bool differs(const QDoubleSpinBox* spin, double stored) {
  return !(std::abs(spin->value() - stored) <= 0.5 * std::pow(10.0, -spin->decimals()));
}

}  // namespace

template <class Field>
void TermFields::watch(QDoubleSpinBox* spin, Field field) {
  auto handler = [this, spin, field] {
    if (updating_) return;
    fuzzy::Variable v = variable_;
    double* target = field(v);
    if (!target || !differs(spin, *target)) return;
    *target = spin->value();
    commit(std::move(v));
  };
  // With keyboard tracking off, valueChanged comes on a step or a typed value's end; the second
  // of the two signals finds nothing changed.
  connect(spin, &QDoubleSpinBox::editingFinished, this, handler);
  connect(spin, &QDoubleSpinBox::valueChanged, this, handler);
}

TermFields::TermFields(QWidget* parent) : QWidget(parent) {
  auto* range_form = new QFormLayout;
  min_ = addDouble(range_form, tr("Minimum"), "min");
  max_ = addDouble(range_form, tr("Maximum"), "max");
  mode_ = new QComboBox(this);
  mode_->setObjectName(QStringLiteral("mode"));
  mode_->addItems({tr("Layout"), tr("Explicit terms")});
  range_form->addRow(tr("Terms"), mode_);

  auto* layout_page = new QWidget(this);
  layout_form_ = new QFormLayout(layout_page);
  layout_form_->setContentsMargins(0, 0, 0, 0);
  layout_shape_ = new QComboBox(layout_page);
  layout_shape_->setObjectName(QStringLiteral("layout_shape"));
  for (auto s : {fuzzy::Shape::triangle, fuzzy::Shape::trapezoid}) {
    layout_shape_->addItem(QString::fromUtf8(fuzzy::shape_name(s)), static_cast<int>(s));
  }
  layout_form_->addRow(tr("Shape"), layout_shape_);
  count_ = addInt(layout_form_, tr("Count"), "count");
  count_->setRange(3, static_cast<int>(fuzzy::kMaxTermsPerVariable) - 1);
  count_->setSingleStep(2);  // layouts are symmetric about a middle term
  sector_ = addFraction(tr("Sector"), "sector");
  sector_terms_ = addInt(layout_form_, tr("Sector terms"), "sector_terms");
  sector_terms_->setRange(1, static_cast<int>(fuzzy::kMaxTermsPerVariable) / 2);
  plateau_ = addFraction(tr("Plateau"), "plateau");
  has_zero_plateau_ = new QCheckBox(tr("own zero plateau"), layout_page);
  has_zero_plateau_->setObjectName(QStringLiteral("has_zero_plateau"));
  layout_form_->addRow(QString(), has_zero_plateau_);
  zero_plateau_ = addFraction(tr("Zero plateau"), "zero_plateau");

  auto* term_page = new QWidget(this);
  term_form_ = new QFormLayout(term_page);
  term_form_->setContentsMargins(0, 0, 0, 0);
  term_ = new QComboBox(term_page);
  term_->setObjectName(QStringLiteral("term"));
  term_form_->addRow(tr("Term"), term_);
  name_ = new QLineEdit(term_page);
  name_->setObjectName(QStringLiteral("name"));
  term_form_->addRow(tr("Name"), name_);
  term_shape_ = new QComboBox(term_page);
  term_shape_->setObjectName(QStringLiteral("term_shape"));
  for (int s = 0; s < fuzzy::kShapeCount; ++s) {
    term_shape_->addItem(QString::fromUtf8(fuzzy::shape_name(static_cast<fuzzy::Shape>(s))), s);
  }
  term_form_->addRow(tr("Shape"), term_shape_);
  for (int i = 0; i < fuzzy::kMaxParams; ++i) {
    params_[i] =
        addDouble(term_form_, QStringLiteral("p%1").arg(i), ("param" + std::to_string(i)).c_str());
  }
  add_ = new QPushButton(tr("Add term"), term_page);
  add_->setObjectName(QStringLiteral("add_term"));
  remove_ = new QPushButton(tr("Remove term"), term_page);
  remove_->setObjectName(QStringLiteral("remove_term"));
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(add_);
  buttons->addWidget(remove_);
  term_form_->addRow(buttons);

  pages_ = new QStackedWidget(this);
  pages_->addWidget(layout_page);
  pages_->addWidget(term_page);
  problems_ = new QLabel(this);
  problems_->setObjectName(QStringLiteral("problems"));
  problems_->setStyleSheet(QStringLiteral("color: #c00000"));
  problems_->setWordWrap(true);
  problems_->hide();
  auto* column = new QVBoxLayout(this);
  column->addLayout(range_form);
  column->addWidget(pages_);
  column->addWidget(problems_);
  column->addStretch(1);

  watch(min_, [](fuzzy::Variable& v) { return &v.min; });
  watch(max_, [](fuzzy::Variable& v) { return &v.max; });
  watch(sector_, [](fuzzy::Variable& v) { return v.layout ? &v.layout->sector : nullptr; });
  watch(plateau_, [](fuzzy::Variable& v) { return v.layout ? &v.layout->plateau : nullptr; });
  watch(zero_plateau_, [](fuzzy::Variable& v) {
    return v.layout && v.layout->zero_plateau ? &*v.layout->zero_plateau : nullptr;
  });
  for (int i = 0; i < fuzzy::kMaxParams; ++i) {
    watch(params_[i], [this, i](fuzzy::Variable& v) -> double* {
      if (selected_ < 0 || selected_ >= static_cast<int>(v.terms.size())) return nullptr;
      auto& p = v.terms[selected_].params;
      return i < static_cast<int>(p.size()) ? &p[i] : nullptr;
    });
  }
  auto on_int = [this](QSpinBox* spin, auto apply) {
    auto handler = [this, spin, apply] {
      if (updating_ || !variable_.layout) return;
      fuzzy::Variable v = variable_;
      if (apply(*v.layout, spin->value())) commit(std::move(v));
    };
    connect(spin, &QSpinBox::editingFinished, this, handler);
    connect(spin, &QSpinBox::valueChanged, this, handler);
  };
  on_int(count_, [](fuzzy::Layout& l, int n) {
    if (l.count == n) return false;
    l.count = n;
    if (!l.names.empty() && static_cast<int>(l.names.size()) != n) l.names.clear();
    return true;
  });
  on_int(sector_terms_, [](fuzzy::Layout& l, int n) {
    if (l.sector_terms == n) return false;
    l.sector_terms = n;
    return true;
  });
  connect(layout_shape_, &QComboBox::activated, this, [this](int index) {
    if (!variable_.layout) return;
    fuzzy::Variable v = variable_;
    v.layout->shape = static_cast<fuzzy::Shape>(layout_shape_->itemData(index).toInt());
    if (v.layout->shape == variable_.layout->shape) return;
    if (v.layout->shape == fuzzy::Shape::triangle) {  // plateaus are for trapezoids only
      v.layout->plateau = 0.0;
      v.layout->zero_plateau.reset();
    }
    commit(std::move(v));
  });
  connect(has_zero_plateau_, &QCheckBox::clicked, this, [this](bool on) {
    if (!variable_.layout) return;
    fuzzy::Variable v = variable_;
    // Starts at the other terms' plateau, which is what the middle term had without its own.
    v.layout->zero_plateau = on ? std::optional<double>(v.layout->plateau) : std::nullopt;
    commit(std::move(v));
  });
  connect(mode_, &QComboBox::activated, this, &TermFields::switchMode);
  connect(term_, &QComboBox::activated, this, &TermFields::pickTerm);
  connect(name_, &QLineEdit::editingFinished, this, [this] {
    if (updating_ || selected_ < 0 || selected_ >= static_cast<int>(variable_.terms.size())) return;
    const std::string name = name_->text().toStdString();
    if (name == variable_.terms[selected_].name) return;
    fuzzy::Variable v = variable_;
    v.terms[selected_].name = name;  // an invalid name is the validator's to report
    commit(std::move(v));
  });
  connect(term_shape_, &QComboBox::activated, this, &TermFields::setTermShape);
  connect(add_, &QPushButton::clicked, this, &TermFields::addTerm);
  connect(remove_, &QPushButton::clicked, this, &TermFields::removeTerm);
  refresh();
}

TermFields::~TermFields() {
  // ~QWidget hides the fields, and the focused one would report editingFinished to a TermFields
  // whose members are gone.
  for (QWidget* child : findChildren<QWidget*>()) child->disconnect(this);
}

QDoubleSpinBox* TermFields::addDouble(QFormLayout* form, const QString& label, const char* name) {
  auto* spin = new QDoubleSpinBox(form->parentWidget() ? form->parentWidget() : this);
  spin->setObjectName(QString::fromLatin1(name));
  spin->setRange(-kFieldLimit, kFieldLimit);
  spin->setKeyboardTracking(false);  // a value counts once typed, not per keystroke
  form->addRow(label, spin);
  return spin;
}

QDoubleSpinBox* TermFields::addFraction(const QString& label, const char* name) {
  QDoubleSpinBox* spin = addDouble(layout_form_, label, name);
  spin->setRange(0.0, 1.0);  // fractions of the half-range or of the way to a neighbour
  spin->setDecimals(4);
  spin->setSingleStep(0.01);
  return spin;
}

QSpinBox* TermFields::addInt(QFormLayout* form, const QString& label, const char* name) {
  auto* spin = new QSpinBox(form->parentWidget() ? form->parentWidget() : this);
  spin->setObjectName(QString::fromLatin1(name));
  spin->setKeyboardTracking(false);
  form->addRow(label, spin);
  return spin;
}

int TermFields::decimalsFor(double min, double max) {
  double width = max - min;
  if (!(width > 0.0) || !std::isfinite(width))
    width = std::max({std::abs(min), std::abs(max), 1.0});
  if (!std::isfinite(width)) return 3;
  return std::clamp(3 - static_cast<int>(std::floor(std::log10(width))), 0, 10);
}

void TermFields::setVariable(const fuzzy::Variable& v, int selected_term) {
  variable_ = v;
  selected_ =
      v.terms.empty() ? -1 : std::clamp(selected_term, 0, static_cast<int>(v.terms.size()) - 1);
  refresh();
}

void TermFields::setProblems(const QStringList& problems) {
  problems_->setText(problems.join('\n'));
  problems_->setVisible(!problems.isEmpty());
}

void TermFields::refresh() {
  updating_ = true;
  const fuzzy::Variable& v = variable_;
  const int decimals = decimalsFor(v.min, v.max);
  const double step = std::pow(10.0, -decimals) * 10.0;
  for (QDoubleSpinBox* spin : {min_, max_}) {
    spin->setDecimals(decimals);
    spin->setSingleStep(step);
  }
  min_->setValue(v.min);
  max_->setValue(v.max);
  mode_->setCurrentIndex(v.layout ? 0 : 1);
  pages_->setCurrentIndex(v.layout ? 0 : 1);
  const fuzzy::Layout l = v.layout.value_or(fuzzy::Layout{});
  const bool trapezoid = l.shape == fuzzy::Shape::trapezoid;
  layout_shape_->setCurrentIndex(layout_shape_->findData(static_cast<int>(l.shape)));
  count_->setValue(l.count);
  sector_->setValue(l.sector);
  sector_terms_->setValue(l.sector_terms);
  // Three terms have no sector: the validator ignores it, so the fields say so.
  sector_->setEnabled(l.count >= 5);
  sector_terms_->setEnabled(l.count >= 5);
  plateau_->setValue(l.plateau);
  has_zero_plateau_->setChecked(l.zero_plateau.has_value());
  zero_plateau_->setValue(l.zero_plateau.value_or(l.plateau));
  zero_plateau_->setEnabled(l.zero_plateau.has_value());
  layout_form_->setRowVisible(plateau_, trapezoid);
  layout_form_->setRowVisible(has_zero_plateau_, trapezoid);
  layout_form_->setRowVisible(zero_plateau_, trapezoid);

  term_->clear();
  for (const auto& t : v.terms) term_->addItem(QString::fromStdString(t.name));
  term_->setCurrentIndex(selected_);
  const bool has_term = selected_ >= 0 && selected_ < static_cast<int>(v.terms.size());
  const fuzzy::Term t = has_term ? v.terms[selected_] : fuzzy::Term{};
  name_->setText(QString::fromStdString(t.name));
  name_->setEnabled(has_term);
  term_shape_->setCurrentIndex(term_shape_->findData(static_cast<int>(t.shape)));
  term_shape_->setEnabled(has_term);
  const auto names = fuzzy::param_names(t.shape);
  for (int i = 0; i < fuzzy::kMaxParams; ++i) {
    const bool shown = has_term && i < static_cast<int>(names.size());
    term_form_->setRowVisible(params_[i], shown);
    if (!shown) continue;
    if (auto* label = qobject_cast<QLabel*>(term_form_->labelForField(params_[i]))) {
      label->setText(QString::fromUtf8(names[i]));
    }
    params_[i]->setDecimals(decimals);
    params_[i]->setSingleStep(step);
    // A missing parameter shows 0 and is filled in on an edit only when typed; the validator
    // reports the count.
    params_[i]->setValue(i < static_cast<int>(t.params.size()) ? t.params[i] : 0.0);
  }
  remove_->setEnabled(has_term);
  updating_ = false;
}

}  // namespace vireo::gstuning
