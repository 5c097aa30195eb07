# The many-particle bed (issue 5) comes here; it will use contact/ and data/ only.
add_library(contactcal_dem INTERFACE)
target_link_libraries(contactcal_dem INTERFACE contactcal_contact contactcal_data)
