# `alight campaign`: Monte Carlo landings, one forked process a run (docs/landing.md).
alight_add_tool(campaign SOURCES campaign_command.cpp LIBS landing_core nlohmann_json::nlohmann_json CLI11::CLI11)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_campaign.py DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/scripts)
