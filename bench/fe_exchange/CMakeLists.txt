# bench/fe_exchange: the FE partner's cost per coupling exchange without the DEM (run.sh).
add_executable(fe_exchange fe_exchange.cpp)
target_link_libraries(fe_exchange PRIVATE shellfe_lib shellfe_partner)
