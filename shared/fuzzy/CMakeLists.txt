# The fuzzy engine: pure C++, no Qt, no I/O (design.md §2 rule 3). Files live in shared/fuzzy_io.
vireo_library(fuzzy
  SOURCES aggregate.cpp controller.cpp controller_slot.cpp definition.cpp layout.cpp problem.cpp
          rule_text.cpp system.cpp terms.cpp validate.cpp
  DEPS vireo::base
  PRIVATE_DEPS vireo::text)
