#pragma once
// The store's handles by name only, for headers that pass them along.
namespace rotary::store {
class Store;
class Connection;
}  // namespace rotary::store
