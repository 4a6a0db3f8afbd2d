#pragma once
// The physical range of every input quantity, in SI units: the one place that says how
// large a deck (or checkpoint) value may be. Each bound is far beyond any real DEM run and
// small enough that the products the engine forms stay finite in double arithmetic:
// mass (density x length^3 <= 4e27 kg), kinetic energy (mass x speed^2 <= 4e44 J), rotational
// energy (mass x length^2 x angular speed^2 <= 4e59 J) and a domain's extent (high - low).
// The deck parsers and the checkpoint reader check against these, so a value outside them
// is refused where it was written, never met as inf or NaN during the run.
namespace meltdem::limits {

// Coordinates, radii, skins, domain bounds (1000 km).
inline constexpr double kMaxLength = 1e6;
// Density (osmium is 2.26e4 kg/m^3; density scaling of up to 1e4 fits).
inline constexpr double kMaxDensity = 1e9;
// Elastic moduli (diamond is 1.2e12 Pa).
inline constexpr double kMaxModulus = 1e15;
// Speed of any particle or wall: the speed of light.
inline constexpr double kMaxSpeed = 299792458.0;
// Angular speed (optically levitated nanospheres spin at about 6e9 rad/s).
inline constexpr double kMaxAngularSpeed = 1e10;
// A mass given directly (a fluid cell's liquid; the Earth is 6e24 kg): at most what
// kMaxDensity x kMaxLength^3 allows, so the mass books stay finite.
inline constexpr double kMaxMass = 1e27;
// Temperatures (the core of the Sun is 1.6e7 K): T^4 of radiation stays finite.
inline constexpr double kMaxTemperature = 1e9;
// Thermal conductivity (diamond is 2.2e3 W/(m K), the best known solids below 1e4).
inline constexpr double kMaxConductivity = 1e6;
// Heat transfer coefficient (boiling and condensation reach 1e5 W/(m^2 K)).
inline constexpr double kMaxHeatTransferCoefficient = 1e9;
// Specific heat (hydrogen is 1.4e4 J/(kg K)).
inline constexpr double kMaxSpecificHeat = 1e6;
// A heat capacity given whole (a fluid cell's, J/K): the largest mass at the largest specific
// heat, so the cell's energy C x T stays finite.
inline constexpr double kMaxHeatCapacity = kMaxMass * kMaxSpecificHeat;
// Latent heat (water's heat of vaporisation is 2.3e6 J/kg, tungsten's 4.5e6 J/kg).
inline constexpr double kMaxLatentHeat = 1e9;
// A heat source on one particle, either sign (the world's power plants together: 1e13 W).
inline constexpr double kMaxPower = 1e20;
// Dynamic viscosity (pitch is 2e8 Pa s, glass at its transition 1e12 Pa s).
inline constexpr double kMaxViscosity = 1e15;
// Particle ids: the ids meltdem numbers after the largest one given stay below INT64_MAX
// (and apart from the contact histories' markers).
inline constexpr long long kMaxParticleId = 1LL << 62;

}  // namespace meltdem::limits
