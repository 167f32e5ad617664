# The Qt6 ground station: link/ (the io thread and the Link, handed to Qt through queued signals),
# live/ (the thumbnail view and its controls), charts/ (attitude and altitude against time),
# attitude/, stereo/, tracking/ (the estimators' panels and overlays), recording/ (everything
# received and every operator action into MCAP), tuning/ (the fuzzy controller tuner), app/ (the
# window, its docks and dialogs) and a thin main.
find_package(Qt6 REQUIRED COMPONENTS Gui Widgets Charts)
set(CMAKE_AUTOMOC ON)

add_subdirectory(link)
add_subdirectory(live)
add_subdirectory(charts)
add_subdirectory(attitude)
add_subdirectory(stereo)
add_subdirectory(fuzzyview)
add_subdirectory(tracking)
add_subdirectory(recording)
add_subdirectory(tuning)
add_subdirectory(app)

vireo_executable(vireo-groundstation SOURCES main.cpp DEPS vireo::gsapp)
