# Command-line tools over the shared libraries (no library of their own).
vireo_executable(vireo-link SOURCES vireo_link.cpp schema_doc.cpp DEPS vireo::link CLI11::CLI11)
