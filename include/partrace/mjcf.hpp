#pragma once
/// \file
/// The MJCF layer: MuJoCo model files to partrace Worlds. Needs tinyxml2 (link partrace::mjcf);
/// not included by partrace.hpp.

#include <partrace/mjcf/actuation.hpp>
#include <partrace/mjcf/geom_inertia.hpp>
#include <partrace/mjcf/load_error.hpp>
#include <partrace/mjcf/mesh_file.hpp>
#include <partrace/mjcf/mesh_properties.hpp>
#include <partrace/mjcf/model_description.hpp>
#include <partrace/mjcf/orientation.hpp>
#include <partrace/mjcf/params.hpp>
#include <partrace/mjcf/parser.hpp>
#include <partrace/mjcf/principal_inertia.hpp>
#include <partrace/mjcf/particle_model.hpp>
#include <partrace/mjcf/world_builder.hpp>
