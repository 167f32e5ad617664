#include "tuning/rule_grid.h"

#include <QComboBox>
#include <QHeaderView>
#include <QPainter>
#include <QStyledItemDelegate>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "fuzzy/layout.h"

namespace vireo::gstuning {
namespace {

// The message of a problem on a cell, kept beside the tooltip so the delegate can outline it.
constexpr int kProblemRole = Qt::UserRole + 1;

const fuzzy::Variable* find_variable(const fuzzy::Definition& d, const std::string& name) {
  for (const auto& v : d.inputs) {
    if (v.name == name) return &v;
  }
  for (const auto& v : d.outputs) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

// The names of a variable's terms; none for a layout terms_of() cannot expand (the grid shows
// definitions being edited, which may be invalid).
std::vector<QString> term_names(const fuzzy::Variable* v) {
  std::vector<QString> out;
  if (!v) return out;
  if (v->layout && !fuzzy::validate_layout(*v->layout, "").empty()) return out;
  for (const auto& t : fuzzy::terms_of(*v)) out.push_back(QString::fromStdString(t.name));
  return out;
}

// "table.cells[3]" -> 3, -1; "table.cells[3][4]" -> 3, 4; anything else nothing.
std::optional<std::pair<int, int>> cell_of(const std::string& field) {
  static constexpr std::string_view kPrefix = "table.cells[";
  if (field.rfind(kPrefix, 0) != 0) return std::nullopt;
  int row = -1, column = -1;
  char tail = 0;
  const char* rest = field.c_str() + kPrefix.size();
  if (std::sscanf(rest, "%d][%d%c", &row, &column, &tail) == 3 && tail == ']' &&
      field.back() == ']' && row >= 0 && column >= 0) {
    return std::pair{row, column};
  }
  if (std::sscanf(rest, "%d%c", &row, &tail) == 2 && tail == ']' && field.back() == ']' &&
      field.find('[', kPrefix.size()) == std::string::npos && row >= 0) {
    return std::pair{row, -1};
  }
  return std::nullopt;
}

}  // namespace

// A combo box of the output's terms as the cell editor; picking one commits at once.
class RuleGrid::Delegate : public QStyledItemDelegate {
 public:
  explicit Delegate(RuleGrid* grid) : QStyledItemDelegate(grid), grid_(grid) {}

  QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem&,
                        const QModelIndex&) const override {
    auto* combo = new QComboBox(parent);
    combo->addItems(grid_->output_terms_);
    connect(combo, &QComboBox::activated, this, [this, combo] {
      auto* self = const_cast<Delegate*>(this);
      emit self->commitData(combo);
      emit self->closeEditor(combo);
    });
    return combo;
  }
  void setEditorData(QWidget* editor, const QModelIndex& index) const override {
    auto* combo = static_cast<QComboBox*>(editor);
    combo->setCurrentIndex(combo->findText(index.data(Qt::DisplayRole).toString()));
  }
  void setModelData(QWidget* editor, QAbstractItemModel* model,
                    const QModelIndex& index) const override {
    const QString term = static_cast<QComboBox*>(editor)->currentText();
    if (!term.isEmpty()) model->setData(index, term, Qt::DisplayRole);
  }
  void paint(QPainter* painter, const QStyleOptionViewItem& option,
             const QModelIndex& index) const override {
    QStyledItemDelegate::paint(painter, option, index);
    if (index.data(kProblemRole).toString().isEmpty()) return;
    painter->save();
    painter->setPen(QPen(QColor(220, 0, 0), 2));
    painter->setBrush(Qt::NoBrush);
    painter->drawRect(QRectF(option.rect).adjusted(1, 1, -1, -1));
    painter->restore();
  }

 private:
  RuleGrid* grid_;
};

RuleGrid::RuleGrid(QWidget* parent) : QTableWidget(parent) {
  setItemDelegate(new Delegate(this));
  setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  setSelectionMode(QAbstractItemView::SingleSelection);
  horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  verticalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  // Background and problem updates change item data too; only a new term is an edit.
  connect(this, &QTableWidget::itemChanged, this, &RuleGrid::cellTextChanged);
}

RuleGrid::~RuleGrid() {
  // An editor open while ~QTableWidget runs may still commit, to a RuleGrid whose table is gone.
  disconnect(this, &QTableWidget::itemChanged, this, &RuleGrid::cellTextChanged);
}

void RuleGrid::setDefinition(const fuzzy::Definition& d) {
  const QSignalBlocker block(this);
  marked_.clear();
  levels_.clear();
  clear();
  has_table_ = d.table.has_value();
  table_ = d.table.value_or(fuzzy::Table{});
  row_terms_ = term_names(find_variable(d, table_.rows));
  column_terms_ = term_names(find_variable(d, table_.columns));
  output_terms_.clear();
  for (const QString& name : term_names(find_variable(d, table_.output))) output_terms_ << name;
  if (!has_table_) {
    setRowCount(0);
    setColumnCount(0);
    setToolTip({});
    return;
  }
  // An incomplete table still shows every cell it has and every cell it lacks (empty).
  std::size_t columns = column_terms_.size();
  for (const auto& row : table_.cells) columns = std::max(columns, row.size());
  const std::size_t rows = std::max(row_terms_.size(), table_.cells.size());
  setRowCount(static_cast<int>(rows));
  setColumnCount(static_cast<int>(columns));
  const QString row_var = QString::fromStdString(table_.rows);
  const QString column_var = QString::fromStdString(table_.columns);
  setToolTip(tr("rows: %1, columns: %2, cells: %3")
                 .arg(row_var, column_var, QString::fromStdString(table_.output)));
  for (std::size_t r = 0; r < rows; ++r) {
    auto* header =
        new QTableWidgetItem(r < row_terms_.size() ? row_terms_[r] : QStringLiteral("?"));
    header->setToolTip(row_var + " is " + header->text());
    setVerticalHeaderItem(static_cast<int>(r), header);
  }
  for (std::size_t c = 0; c < columns; ++c) {
    auto* header =
        new QTableWidgetItem(c < column_terms_.size() ? column_terms_[c] : QStringLiteral("?"));
    header->setToolTip(column_var + " is " + header->text());
    setHorizontalHeaderItem(static_cast<int>(c), header);
  }
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      const bool present = r < table_.cells.size() && c < table_.cells[r].size();
      auto* item =
          new QTableWidgetItem(present ? QString::fromStdString(table_.cells[r][c]) : QString());
      item->setTextAlignment(Qt::AlignCenter);
      setItem(static_cast<int>(r), static_cast<int>(c), item);
      item->setToolTip(cellToolTip(static_cast<int>(r), static_cast<int>(c)));
    }
  }
  levels_.assign(rows * columns, 0);
}

QString RuleGrid::cellToolTip(int row, int column) const {
  const QTableWidgetItem* cell = item(row, column);
  return QStringLiteral("if %1 is %2 and %3 is %4 then %5 is %6")
      .arg(QString::fromStdString(table_.rows), verticalHeaderItem(row)->text(),
           QString::fromStdString(table_.columns), horizontalHeaderItem(column)->text(),
           QString::fromStdString(table_.output), cell ? cell->text() : QString());
}

void RuleGrid::cellTextChanged(QTableWidgetItem* changed) {
  const int r = changed->row(), c = changed->column();
  if (r < 0 || c < 0) return;
  const std::string term = changed->text().toStdString();
  if (static_cast<std::size_t>(r) >= table_.cells.size()) table_.cells.resize(r + 1);
  auto& row = table_.cells[r];
  if (static_cast<std::size_t>(c) < row.size() && row[c] == term) return;
  if (static_cast<std::size_t>(c) >= row.size()) row.resize(c + 1);
  row[c] = term;
  {
    const QSignalBlocker block(this);
    if (changed->data(kProblemRole).toString().isEmpty()) changed->setToolTip(cellToolTip(r, c));
  }
  emit tableEdited(table_);
}

int RuleGrid::heatLevel(double strength) {
  if (!(strength > 0.0)) return 0;  // NaN too
  return static_cast<int>(std::lround(std::min(strength, 1.0) * kHeatLevels));
}

QColor RuleGrid::heatColor(int level) {
  const double t = std::clamp(level, 0, kHeatLevels) / static_cast<double>(kHeatLevels);
  return QColor(255, static_cast<int>(std::lround(255 - t * (255 - 140))),
                static_cast<int>(std::lround(255 - t * 255)));
}

void RuleGrid::setStrengths(const std::vector<double>& strengths) {
  const int columns = columnCount();
  const QSignalBlocker block(this);
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    const int level = i < strengths.size() ? heatLevel(strengths[i]) : 0;
    if (level == levels_[i]) continue;
    levels_[i] = level;
    QTableWidgetItem* cell = item(static_cast<int>(i) / columns, static_cast<int>(i) % columns);
    if (!cell) continue;
    if (level == 0) {
      cell->setData(Qt::BackgroundRole, QVariant());
      cell->setData(Qt::ForegroundRole, QVariant());
    } else {
      cell->setBackground(heatColor(level));
      cell->setForeground(QColor(Qt::black));  // readable on the heat in a dark palette too
    }
  }
}

void RuleGrid::clearProblems() {
  for (QTableWidgetItem* cell : marked_) {
    cell->setData(kProblemRole, QVariant());
    cell->setToolTip(cellToolTip(cell->row(), cell->column()));
  }
  marked_.clear();
}

void RuleGrid::setProblems(const fuzzy::Problems& problems) {
  const QSignalBlocker block(this);
  clearProblems();
  auto mark = [this](QTableWidgetItem* cell, const QString& message) {
    if (!cell) return;
    const QString before = cell->data(kProblemRole).toString();
    const QString text = before.isEmpty() ? message : before + "\n" + message;
    if (before.isEmpty()) marked_.push_back(cell);
    cell->setData(kProblemRole, text);
    cell->setToolTip(text);
  };
  for (const auto& p : problems) {
    const auto where = cell_of(p.field);
    if (!where || where->first >= rowCount()) continue;
    const QString message = QString::fromStdString(p.message);
    if (where->second >= 0) {
      mark(item(where->first, where->second), message);
    } else {
      for (int c = 0; c < columnCount(); ++c) mark(item(where->first, c), message);
    }
  }
  viewport()->update();
}

}  // namespace vireo::gstuning
