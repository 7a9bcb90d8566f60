#include "server/simulations/aero_request.hpp"

#include <cmath>

#include "analysis/aero/dataset_aero_model.hpp"
#include "analysis/aero/oscillation_table.hpp"
#include "server/json/field_reader.hpp"
#include "server/simulations/gtm_t2_aero.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/oscillation_repository.hpp"

namespace rotary::simulations {
namespace {

using store::Id;

// More settings than ControlInterpolation takes would be refused there anyway.
constexpr std::size_t max_datasets = 64;

std::vector<Id> ids_of(json::FieldReader& r, std::string_view key, std::size_t max_size) {
  const std::vector<double> values = r.number_array(key, max_size);
  std::vector<Id> ids;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] >= 1 && std::trunc(values[i]) == values[i] && values[i] < 9e15)) {
      throw json::FieldError(r.path_of(key) + "[" + std::to_string(i) + "]", "must be a positive integer id");
    }
    ids.push_back(static_cast<Id>(values[i]));
  }
  return ids;
}

std::vector<store::DatasetRecord> datasets_of(store::Connection& c, json::FieldReader& a, Id aircraft_id) {
  std::vector<store::DatasetRecord> out;
  const bool by_ids = a.has("dataset_ids");
  if (by_ids == a.has("configuration_id")) {
    throw json::FieldError(a.path_of("dataset_ids"), "give dataset_ids or configuration_id (one of them)");
  }
  if (by_ids) {
    const auto ids = ids_of(a, "dataset_ids", max_datasets);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::string where = a.path_of("dataset_ids") + "[" + std::to_string(i) + "]";
      const auto d = store::find_dataset(c, ids[i]);
      if (!d || d->aircraft_id != aircraft_id) {
        throw json::FieldError(where,
                               "aircraft " + std::to_string(aircraft_id) + " has no dataset " + std::to_string(ids[i]));
      }
      if (!out.empty() && d->configuration_id != out.front().configuration_id) {
        throw json::FieldError(where, "dataset " + std::to_string(ids[i]) + " is of configuration '" +
                                          d->configuration_name + "', dataset " + std::to_string(out.front().id) +
                                          " of '" + out.front().configuration_name +
                                          "': one configuration's datasets make one aircraft's aerodynamics");
      }
      out.push_back(*d);
    }
    return out;
  }
  const Id cfg = a.integer("configuration_id");
  const auto config = store::find_configuration(c, cfg);
  if (!config || config->aircraft_id != aircraft_id) {
    throw json::FieldError(a.path_of("configuration_id"),
                           "aircraft " + std::to_string(aircraft_id) + " has no configuration " + std::to_string(cfg));
  }
  for (const auto& d : store::list_datasets(c, aircraft_id)) {
    if (d.configuration_id == cfg && d.point_count > 0) out.push_back(d);
  }
  if (out.empty()) {
    throw json::FieldError(a.path_of("configuration_id"),
                           "configuration " + std::to_string(cfg) + " has no dataset with points");
  }
  return out;
}

std::vector<analysis::BuildupTerm> oscillation_terms(store::Connection& c, json::FieldReader& a, Id aircraft_id) {
  std::vector<analysis::BuildupTerm> terms;
  const std::string offsets = a.optional_string("oscillation_offsets").value_or("removed");
  if (offsets != "removed" && offsets != "as_tabulated") {
    throw json::FieldError(a.path_of("oscillation_offsets"), "must be removed or as_tabulated");
  }
  if (!a.has("oscillation_table_ids")) return terms;
  const auto ids = ids_of(a, "oscillation_table_ids", 3);
  std::vector<std::pair<std::string, Id>> rates;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string where = a.path_of("oscillation_table_ids") + "[" + std::to_string(i) + "]";
    const auto rec = store::find_oscillation_table(c, ids[i]);
    if (!rec || rec->aircraft_id != aircraft_id) {
      throw json::FieldError(
          where, "aircraft " + std::to_string(aircraft_id) + " has no oscillation table " + std::to_string(ids[i]));
    }
    for (const auto& [rate, other] : rates) {
      if (rate == rec->rate) {
        throw json::FieldError(where, "table " + std::to_string(other) + " is already over " + rate +
                                          ": two would count the same derivatives twice");
      }
    }
    rates.emplace_back(rec->rate, rec->id);
    auto table = analysis::parse_oscillation_table(store::oscillation_table_csv(c, rec->id).value_or(""), rec->name);
    terms.push_back(offsets == "removed" ? analysis::without_zero_rate_offset(std::move(table.term))
                                         : std::move(table.term));
  }
  return terms;
}

analysis::AeroModelPtr datasets_model(store::Connection& c, json::FieldReader& a, Id aircraft_id) {
  analysis::DatasetAeroInputs in;
  for (const auto& d : datasets_of(c, a, aircraft_id)) {
    analysis::RotaryDataset rd{"dataset " + std::to_string(d.id), d.controls, {}};
    rd.points.reserve(static_cast<std::size_t>(d.point_count));
    store::for_each_point(c, d.id, [&](const store::StoredPoint& p) { rd.points.push_back(p.point); });
    in.datasets.push_back(std::move(rd));
  }
  in.increments = oscillation_terms(c, a, aircraft_id);
  try {
    return std::make_shared<const analysis::DatasetAeroModel>(std::move(in));
  } catch (const analysis::DatasetModelError& e) {
    throw json::FieldError(a.path(), e.what());
  }
}

}  // namespace

analysis::AeroModelPtr read_aero(store::Connection& c, json::FieldReader& a, Id aircraft_id) {
  const std::string model = a.string("model");
  analysis::AeroModelPtr out;
  if (model == "gtm-t2") {
    out = gtm_t2_simulation_model();
  } else if (model == "datasets") {
    out = datasets_model(c, a, aircraft_id);
  } else {
    throw json::FieldError(a.path_of("model"),
                           "must be gtm-t2 (the embedded GTM T2 database) or datasets (the aircraft's stored "
                           "rotary-balance datasets)");
  }
  a.finish();
  return out;
}

}  // namespace rotary::simulations
