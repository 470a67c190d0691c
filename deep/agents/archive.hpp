#pragma once

// Helpers that put the non-tensor state of a run (scalars, RNG engines, tuned temperatures,
// torch generators) into torch archives, so one checkpoint file holds everything.

#include <ATen/core/Generator.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <cstdint>
#include <string>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/temperature.hpp"

namespace maxinfo::deep {

// Writes a float64 scalar under key.
void write_double(torch::serialize::OutputArchive& archive, const std::string& key, double value);
// Reads a float64 scalar written by write_double; a missing key throws torch's c10::Error.
double read_double(torch::serialize::InputArchive& archive, const std::string& key);
// Writes an int64 scalar under key.
void write_int(torch::serialize::OutputArchive& archive, const std::string& key,
               std::int64_t value);
// Reads an int64 scalar written by write_int; a missing key throws torch's c10::Error.
std::int64_t read_int(torch::serialize::InputArchive& archive, const std::string& key);
// Writes a text (as uint8 bytes) under key.
void write_text(torch::serialize::OutputArchive& archive, const std::string& key,
                const std::string& text);
// Reads a text written by write_text; a missing key throws torch's c10::Error.
std::string read_text(torch::serialize::InputArchive& archive, const std::string& key);
// Writes an engine's full state under key.
void write_rng(torch::serialize::OutputArchive& archive, const std::string& key,
               const core::Rng& rng);
// Restores an engine written by write_rng; a state that does not parse throws Error.
void read_rng(torch::serialize::InputArchive& archive, const std::string& key, core::Rng& rng);
// Writes a tuned temperature's state under key.
void write_temperature(torch::serialize::OutputArchive& archive, const std::string& key,
                       const core::DualTemperature& t);
// Restores a temperature written by write_temperature; a wrong size or a non-finite state
// throws Error (a missing key, torch's c10::Error).
void read_temperature(torch::serialize::InputArchive& archive, const std::string& key,
                      core::DualTemperature& t);
// Writes a torch generator's state under key.
void write_generator(torch::serialize::OutputArchive& archive, const std::string& key,
                     const at::Generator& generator);
// Restores a generator written by write_generator; a missing key throws torch's c10::Error.
void read_generator(torch::serialize::InputArchive& archive, const std::string& key,
                    at::Generator& generator);
// Writes module's parameters and buffers, and optimizer's state, under prefix.
template <class Module, class Optimizer>
void write_trainable(torch::serialize::OutputArchive& archive, const std::string& prefix,
                     const Module& module, const Optimizer& optimizer) {
  torch::serialize::OutputArchive m, o;
  module.save(m);
  optimizer.save(o);
  archive.write(prefix + "/module", m);
  archive.write(prefix + "/optimizer", o);
}
// Restores what write_trainable wrote; a missing key throws torch's c10::Error.
template <class Module, class Optimizer>
void read_trainable(torch::serialize::InputArchive& archive, const std::string& prefix,
                    Module& module, Optimizer& optimizer) {
  torch::serialize::InputArchive m, o;
  archive.read(prefix + "/module", m);
  archive.read(prefix + "/optimizer", o);
  module.load(m);
  optimizer.load(o);
}

}  // namespace maxinfo::deep
