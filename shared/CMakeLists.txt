add_subdirectory(protocol)
add_subdirectory(transport)
add_subdirectory(link)
add_subdirectory(tools)
