# campaign: property-based verification campaigns over random worlds, formulas and adversaries
# (docs/verify.md), with seeds, shards (--shard K/N for GNU parallel or a Slurm job array), CSV
# output and --merge of the shards' CSV files into one summary. The cases are tlmp::verify's
# (run_case); the experiment's plumbing — CSV rows, shards, the summary table — is the library
# tlmp::campaign here, tested in tests/campaign.
add_library(tlmp_campaign csv.cpp shards.cpp summary.cpp)
add_library(tlmp::campaign ALIAS tlmp_campaign)
target_include_directories(tlmp_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tlmp_campaign PUBLIC tlmp::verify PRIVATE tlmp::logic tlmp::options)
target_compile_features(tlmp_campaign PUBLIC cxx_std_20)
add_executable(campaign main.cpp)
target_link_libraries(campaign PRIVATE tlmp::campaign tlmp::verify tlmp::abstraction tlmp::logic tlmp::options)
