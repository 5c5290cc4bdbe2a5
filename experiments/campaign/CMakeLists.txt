# campaign: property-based verification campaigns over random worlds, formulas and adversaries
# (docs/verify.md), with seeds, shards (--shard K/N for GNU parallel or a Slurm job array), CSV
# output and --merge of the shards' CSV files into one summary.
add_executable(campaign main.cpp)
target_link_libraries(campaign PRIVATE tlmp::verify tlmp::abstraction tlmp::logic tlmp::options)
