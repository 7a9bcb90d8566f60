#pragma once
// The committed trainer data the trainer tests and benchmarks read: JSON files of the
// source tree, and the TA-4J parameter set read once.
#include <boost/json/parse.hpp>
#include <boost/json/value.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "server/trainers/trainer_json.hpp"

namespace rotary::trainer_test {

inline boost::json::value load_json(const std::string& rel) {
  std::ifstream f(std::filesystem::path(ROTARY_SOURCE_DIR) / rel);
  if (!f) throw std::runtime_error("cannot open " + rel);
  std::stringstream ss;
  ss << f.rdbuf();
  return boost::json::parse(ss.str());
}

inline const trainers::TrainerDocument& ta4j_document() {
  static const trainers::TrainerDocument doc = trainers::read_trainer(load_json("data/trainers/ta4j.json"));
  return doc;
}

}  // namespace rotary::trainer_test
