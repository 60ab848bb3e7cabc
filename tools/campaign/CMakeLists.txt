# `alight campaign`: Monte Carlo landings, one forked process a run, and the
# merge of its shards (docs/campaigns.md).
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # the SHA-256 of a campaign's graph and binaries
alight_add_tool(campaign SOURCES campaign_command.cpp campaign.cpp campaign_merge.cpp
                LIBS landing_core nlohmann_json::nlohmann_json CLI11::CLI11 OpenSSL::Crypto)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_campaign.py DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/scripts)
