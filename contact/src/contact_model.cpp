#include "contactcal/contact/contact_model.h"

#include <string>

#include "contactcal/contact/parameter_set.h"

namespace contactcal {

namespace {

template <class Model>
void require_materials(const Material& a, const Material& b, std::string_view slot,
                       std::string_view parameter) {
  if (std::isnan(a.youngs_modulus) || std::isnan(a.poisson_ratio) ||
      std::isnan(b.youngs_modulus) || std::isnan(b.poisson_ratio))
    throw InputError(std::string(slot) + "." + std::string(Model::model_name) + "." +
                     std::string(parameter) +
                     " is not given and cannot be derived: the particle and surface need "
                     "youngs_modulus [Pa] and poisson_ratio [1]");
}

}  // namespace

template <>
void ContactModel<double>::resolve(const Material& material_i, const Material& material_j) {
  // Derived parameters.
  if (auto* hertz = std::get_if<HertzNormal<double>>(&normal)) {
    if (std::isnan(hertz->effective_modulus)) {
      require_materials<HertzNormal<double>>(material_i, material_j, "normal", "effective_modulus");
      hertz->effective_modulus = effective_modulus(material_i, material_j);
    }
    if (std::isnan(hertz->tsuji_alpha)) hertz->tsuji_alpha = tsuji_alpha_for(hertz->restitution);
  }
  std::visit(
      [&](auto& model) {
        using Model = std::decay_t<decltype(model)>;
        if constexpr (requires { model.shear_modulus; }) {
          if (std::isnan(model.shear_modulus)) {
            require_materials<Model>(material_i, material_j, "sliding", "shear_modulus");
            model.shear_modulus = effective_shear_modulus(material_i, material_j);
          }
        }
      },
      sliding);
  if (auto* linear_adhesion = std::get_if<LinearReversibleAdhesion<double>>(&adhesion)) {
    if (std::isnan(linear_adhesion->k_c)) {
      // Chapter after Eq. 9: "For simplicity, we use k_c = k1".
      if (const auto* linear = std::get_if<LinearNormal<double>>(&normal))
        linear_adhesion->k_c = linear->stiffness;
      else if (const auto* plastic = std::get_if<LudingPlasticNormal<double>>(&normal))
        linear_adhesion->k_c = plastic->k1;
      else
        throw InputError(
            "adhesion.linear_reversible.k_c [N/m] must be given with normal model hertz (the "
            "chapter's k_c = k1 needs a linear or luding_plastic normal model)");
    }
  }

  // Compatibility of the slot choices.
  const std::string sinter_name(model_name_of(sinter));
  if (sinter.index() != 0) {
    const auto* plastic = std::get_if<LudingPlasticNormal<double>>(&normal);
    if (!plastic || plastic->form != PlasticForm::chapter)
      throw InputError("sinter model " + sinter_name +
                       " acts on the plastic overlap of Eq. 13 and needs normal model "
                       "luding_plastic with form chapter; found normal model " +
                       std::string(model_name_of(normal)) +
                       (plastic ? " with form luding2008" : ""));
    if (adhesion.index() == 0)
      throw InputError("sinter model " + sinter_name +
                       " divides by the adhesion force f_a (Eq. 13) and needs an adhesion model "
                       "(linear_reversible or dmt); found adhesion model none");
  }

  // Everything, including derived values, within range.
  auto check_slot = [](const auto& slot, std::string_view name) {
    std::visit([&](const auto& model) { validate(model, name); }, slot);
  };
  check_slot(normal, "normal");
  check_slot(adhesion, "adhesion");
  check_slot(sliding, "sliding");
  check_slot(rolling, "rolling");
  check_slot(torsion, "torsion");
  check_slot(sinter, "sinter");
}

std::string_view number_parameter_unit(std::string_view slot, std::string_view model_name,
                                       std::string_view parameter) {
  if (slot == "normal") return number_unit_by_name<NormalSlot<double>>(model_name, parameter);
  if (slot == "adhesion") return number_unit_by_name<AdhesionSlot<double>>(model_name, parameter);
  if (slot == "sliding") return number_unit_by_name<SlidingSlot<double>>(model_name, parameter);
  if (slot == "rolling") return number_unit_by_name<RollingSlot<double>>(model_name, parameter);
  if (slot == "torsion") return number_unit_by_name<TorsionSlot<double>>(model_name, parameter);
  if (slot == "sinter") return number_unit_by_name<SinterSlot<double>>(model_name, parameter);
  return {};
}

void set_slot(ContactModel<double>& model, std::string_view slot, std::string_view model_name,
              const NamedValues& values) {
  if (slot == "normal")
    model.normal = make_by_name<NormalSlot<double>>(model_name, values, slot);
  else if (slot == "adhesion")
    model.adhesion = make_by_name<AdhesionSlot<double>>(model_name, values, slot);
  else if (slot == "sliding")
    model.sliding = make_by_name<SlidingSlot<double>>(model_name, values, slot);
  else if (slot == "rolling")
    model.rolling = make_by_name<RollingSlot<double>>(model_name, values, slot);
  else if (slot == "torsion")
    model.torsion = make_by_name<TorsionSlot<double>>(model_name, values, slot);
  else if (slot == "sinter")
    model.sinter = make_by_name<SinterSlot<double>>(model_name, values, slot);
  else
    throw InputError(values.source + ": unknown slot \"" + std::string(slot) +
                     "\"; the slots are normal, adhesion, sliding, rolling, torsion, sinter");
}

namespace {

template <class Slot>
SlotDescription describe_slot(const Slot& slot, std::string_view name) {
  SlotDescription out;
  out.slot = name;
  std::visit(
      [&](const auto& model) {
        using Model = std::decay_t<decltype(model)>;
        out.model = Model::model_name;
        Model::visit(model, [&](const auto& info, const auto& field) {
          if constexpr (std::is_same_v<std::decay_t<decltype(info)>, ParameterInfo>) {
            out.numbers.emplace_back(std::string(info.name), field);
            out.units.emplace_back(info.unit);
          } else {
            out.choices.emplace_back(std::string(info.name),
                                     std::string(info.options[static_cast<int>(field)]));
          }
        });
      },
      slot);
  return out;
}

}  // namespace

std::vector<SlotDescription> describe(const ContactModel<double>& model) {
  return {describe_slot(model.normal, "normal"),   describe_slot(model.adhesion, "adhesion"),
          describe_slot(model.sliding, "sliding"), describe_slot(model.rolling, "rolling"),
          describe_slot(model.torsion, "torsion"), describe_slot(model.sinter, "sinter")};
}

void Particle::check(std::string_view where) const {
  if (std::isnan(radius)) throw InputError(std::string(where) + ".radius: missing (expected a radius > 0 in m)");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw InputError(std::string(where) + ".radius = " + detail::format_number(radius) +
                     " m: expected > 0");
  if (std::isnan(density))
    throw InputError(std::string(where) + ".density: missing (expected a density > 0 in kg/m^3)");
  if (!(density > 0.0) || !std::isfinite(density))
    throw InputError(std::string(where) + ".density = " + detail::format_number(density) +
                     " kg/m^3: expected > 0");
  if (!std::isnan(material.youngs_modulus) || !std::isnan(material.poisson_ratio))
    material.check(where);
}

ContactModel<double> ParameterSet::particle_wall() const {
  ContactModel<double> model = contact;
  model.resolve(particle.material, surface);
  return model;
}

ContactModel<double> ParameterSet::particle_particle() const {
  ContactModel<double> model = contact;
  model.resolve(particle.material, particle.material);
  return model;
}

void ParameterSet::check() const {
  particle.check("particle");
  if (!std::isnan(surface.youngs_modulus) || !std::isnan(surface.poisson_ratio))
    surface.check("surface");
  (void)particle_wall();
}

template ContactForces<double> ContactModel<double>::evaluate(
    const ContactGeometry<double>&, const ContactKinematics<double>&, ContactState<double>&,
    double, double, const ContactKinematics<double>*) const;

}  // namespace contactcal
