add_subdirectory(runtime)
vireo_executable(vireo-agent SOURCES main.cpp DEPS vireo::runtime)
