# leash_recorded: recorded data formats. SigMF AoA recordings of the switched array (own reader and
# writer: no SigMF library is packaged in Debian; the data file is memory-mapped).
leash_add_library(recorded
  SOURCES
    src/sigmf_common.cc
    src/sigmf_reader.cc
    src/sigmf_writer.cc
  PUBLIC_DEPS leash::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
