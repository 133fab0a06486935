#pragma once
// The contact laws ([dem] contact_model): one file each, one row each in
// the table below. A law is a struct with `name`, `help` and
//   template <int D> static Force<D> evaluate(Kinematics, PairMass, PairProps, TangentialHistory&, dt)
//   template <int D> static double energy(overlap, PairMass, PairProps, const TangentialHistory&)
//   static double contact_time(PairMass, PairProps, impact speed)
// The scene names one; it is resolved once at set-up into a ContactModel
// and visited once per force evaluation, never per contact. Rolling
// resistance (rolling.hpp) adds to whichever law. docs/architecture.md:
// adding a law.
#include <string_view>
#include <variant>

#include "ibdem/dem/contact/hertz_mindlin.hpp"
#include "ibdem/dem/contact/hooke.hpp"
#include "ibdem/util/model_table.hpp"

namespace ibdem::contact {

using ContactModel = std::variant<HertzMindlin, Hooke>;  // the table: one entry per law

inline const ModelRows<ContactModel>& contact_laws() { return model_rows<ContactModel>(); }
inline const ModelRow<ContactModel>* find_contact_law(std::string_view name) { return find_model<ContactModel>(name); }
inline const char* name_of(const ContactModel& m) { return model_name(m); }

inline double contact_time(const ContactModel& m, const PairMass& pm, const PairProps& p, double speed) {
  return std::visit([&](const auto& law) { return law.contact_time(pm, p, speed); }, m);
}

}  // namespace ibdem::contact
