#include "server/simulations/card_json.hpp"

#include "server/json/field_reader.hpp"
#include "server/json/json_text.hpp"

namespace rotary::simulations {
namespace {

const boost::json::array& array_of(json::FieldReader& r, std::string_view key, bool required) {
  static const boost::json::array empty;
  const auto* v = r.optional_value(key);
  if (v == nullptr) {
    if (required) throw json::FieldError(r.path_of(key), "is required");
    return empty;
  }
  if (!v->is_array()) throw json::FieldError(r.path_of(key), "must be an array");
  return v->as_array();
}

analysis::CardCheck read_check(const boost::json::value& v, const std::string& path) {
  json::FieldReader r(v, path);
  analysis::CardCheck c;
  c.quantity = r.string("quantity");
  c.min = r.optional_number("min");
  c.max = r.optional_number("max");
  c.equals = r.optional_string("equals");
  r.finish();
  return c;
}

analysis::CardItem read_item(const boost::json::value& v, const std::string& path) {
  json::FieldReader r(v, path);
  analysis::CardItem item;
  item.id = r.optional_string("id").value_or("");
  item.test_item = r.string("test_item");
  item.phase = r.string("phase");
  item.control_input = r.optional_string("control_input").value_or("");
  const auto& checks = array_of(r, "checks", true);
  for (std::size_t j = 0; j < checks.size(); ++j) {
    item.checks.push_back(read_check(checks[j], r.path_of("checks") + "[" + std::to_string(j) + "]"));
  }
  r.finish();
  return item;
}

boost::json::value to_json(const analysis::Measured& m) {
  if (const auto* d = std::get_if<double>(&m)) return *d;
  if (const auto* s = std::get_if<std::string>(&m)) return boost::json::value(*s);
  return nullptr;
}

}  // namespace

analysis::TestCard read_test_card(const boost::json::value& v) {
  json::FieldReader r(v, "");
  analysis::TestCard card;
  card.name = r.string("name");
  card.notes = r.optional_string("notes").value_or("");
  const auto& items = array_of(r, "items", true);
  if (items.empty()) throw json::FieldError("items", "a card needs at least one item");
  for (std::size_t i = 0; i < items.size(); ++i) {
    card.items.push_back(read_item(items[i], "items[" + std::to_string(i) + "]"));
  }
  r.finish();
  try {
    analysis::validate_card(card);
  } catch (const analysis::CardError& e) {
    throw json::FieldError(e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return card;
}

boost::json::object to_json(const analysis::CardResult& r) {
  boost::json::array items;
  for (const auto& it : r.items) {
    boost::json::array checks;
    for (const auto& c : it.checks) {
      boost::json::object o{{"quantity", c.check.quantity},
                            {"min", json::or_null(c.check.min)},
                            {"max", json::or_null(c.check.max)},
                            {"measured", to_json(c.measured)},
                            {"passed", c.passed}};
      if (c.check.equals) o["equals"] = *c.check.equals;
      if (!c.passed) o["why"] = c.why;
      checks.push_back(std::move(o));
    }
    items.push_back({{"id", it.id},
                     {"test_item", it.test_item},
                     {"phase", it.phase},
                     {"passed", it.passed},
                     {"checks", std::move(checks)}});
  }
  return {{"name", r.name},
          {"passed", r.passed},
          {"checks_passed", r.checks_passed},
          {"checks_failed", r.checks_failed},
          {"items", std::move(items)}};
}

}  // namespace rotary::simulations
