# The Qt6 ground station: link/ (the io thread and the Link, handed to Qt through queued signals),
# app/ (the window, its docks and dialogs) and a thin main.
find_package(Qt6 REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)

add_subdirectory(link)
add_subdirectory(app)

vireo_executable(vireo-groundstation SOURCES main.cpp DEPS vireo::gsapp)
