# The fuzzy tuner (issue 16): a dock (tuner_panel) with one page (slot_page) per controller slot,
# each over its model (slot_tuner: what runs, the editor, the apply in flight), and the editing
# widgets its pages are made of: the rule table as a grid with live firing strengths (rule_grid), the explicit
# IF-THEN rules as text (rules_editor) and one variable's exact numbers (term_fields, its
# structural edits in term_fields_edit.cpp).
vireo_library(gstuning
  SOURCES rule_grid.cpp rules_editor.cpp slot_page.cpp slot_page_update.cpp slot_tuner.cpp
          term_fields.cpp term_fields_edit.cpp tuner_panel.cpp
  DEPS vireo::gsfuzzyview vireo::gslink vireo::fuzzy vireo::fuzzy_io Qt6::Widgets)
