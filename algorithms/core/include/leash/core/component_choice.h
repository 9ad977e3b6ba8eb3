#pragma once
/// @file component_choice.h
/// A component chosen by name in a spec: the `type:` key and that type's own section,
/// `{type: NAME, NAME: {...its own params...}}` (e.g. `tracker: {type: beacon_only, beacon_only: {...}}`).
///
/// Each implementation owns its Params type; this holder keeps the chosen one type-erased, so a Params
/// struct of one component can name another (the beacon-only tracker's `estimator`) without knowing the
/// implementations. The experiments layer's component registry (experiments/components.h) reads,
/// validates, writes, documents and builds it; algorithms never look inside.

#include <memory>
#include <string>
#include <type_traits>
#include <utility>

namespace leash {

/// The choice of one implementation of interface `Interface`.
template <class Interface>
struct ComponentChoice {
  using interface_type = Interface;    ///< which registry the choice belongs to
  std::string type;                    ///< the registry name of the implementation
  std::shared_ptr<const void> params;  ///< its Params as read and validated; null = that type's defaults

  ComponentChoice() = default;
  /// The default choice: implementation `default_type` with its default params.
  explicit ComponentChoice(std::string default_type) : type(std::move(default_type)) {}
};

/// True for ComponentChoice<I>.
template <class T>
struct IsComponentChoice : std::false_type {};
template <class I>
struct IsComponentChoice<ComponentChoice<I>> : std::true_type {};

}  // namespace leash
