// A particle-trace study of any supported MJCF file: its named physical quantities perturbed from
// the command line, a start from one of its keyframes (and an optional push), and either no
// control or a PD controller holding the start pose through the file's own actuators.
//
//   mjcf_particles [FILE] --perturb torso.mass=normal_relative(0.2) --push 0.5,0,0 --controller hold
//
// FILE defaults to MuJoCo's humanoid.xml from the libmujoco-samples package. `--perturb` may be
// given several times; `--perturb-file` reads NAME=DISTRIBUTION lines ('#' starts a comment).
// `--list` prints every perturbable name and exits.

#include <partrace/io/experiment.hpp>
#include <partrace/mjcf.hpp>
#include <partrace/particle.hpp>
#include <partrace/sampling/runtime_fields.hpp>

#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace partrace;
using mjcf::MjcfModel;

namespace {

// Holds the start pose with the file's actuators when the task says so (else every ctrl is 0): a
// motor gets ctrl = (kp (q* - q) - kd qdot) / gear, a position actuator ctrl = gear q* (it is a
// PD itself), a velocity actuator 0. Made from the nominal Params, so it knows the nominal gears.
class HoldPose {
 public:
  explicit HoldPose(const MjcfModel::Params& nominal)
      : description_(nominal.description()), task_(nominal.task), target_(description_.default_qpos()) {
    if (task_.keyframe >= 0) target_ = description_.keyframes[task_.keyframe].qpos;
    // The sensors' joint channels are the hinge and slide dofs in order; find each actuator's.
    std::vector<int> encoder_of_dof(description_.nv(), -1);
    int encoder = 0;
    for (const mjcf::JointDescription& joint : description_.joints) {
      if (joint.kind == mjcf::JointKind::hinge || joint.kind == mjcf::JointKind::slide) encoder_of_dof[joint.dof_index] = encoder++;
    }
    for (const mjcf::ActuatorDescription& actuator : description_.actuators) encoder_.push_back(encoder_of_dof[description_.joints[actuator.joint].dof_index]);
  }

  double period() const { return task_.hold ? task_.control_period : std::numeric_limits<double>::infinity(); }

  void control(const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
    command.setZero();
    if (!task_.hold) return;
    for (int a = 0; a < description_.nu(); ++a) {
      const mjcf::ActuatorDescription& actuator = description_.actuators[a];
      const double target = target_(description_.joints[actuator.joint].qpos_index);
      const double position = readings.joint_position(encoder_[a]);
      const double velocity = readings.joint_velocity(encoder_[a]);
      switch (actuator.kind) {
        case mjcf::ActuatorKind::motor:
          command(a) = (task_.hold_stiffness * (target - position) - task_.hold_damping * velocity) / actuator.gear;
          break;
        case mjcf::ActuatorKind::position: command(a) = actuator.gear * target; break;
        case mjcf::ActuatorKind::velocity: command(a) = 0.0; break;
      }
    }
  }

 private:
  mjcf::ModelDescription description_;
  mjcf::TraceTask task_;
  Eigen::VectorXd target_;
  std::vector<int> encoder_;
};

using ImportedParticle = Particle<MjcfModel, RuntimeFields, HoldPose>;

// Splits "NAME=DISTRIBUTION" and binds it; throws std::invalid_argument naming the text.
void bind_perturbation(RuntimeFields& fields, const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw std::invalid_argument("--perturb '" + text + "': expected NAME=DISTRIBUTION");
  fields.bind(text.substr(0, equals), parse_distribution(text.substr(equals + 1)));
}

Vector3 parse_push(const std::string& text) {
  Vector3 push = Vector3::Zero();
  if (text.empty()) return push;
  std::istringstream in(text);
  char comma = 0;
  if (!(in >> push.x() >> comma >> push.y() >> comma >> push.z())) throw std::invalid_argument("--push '" + text + "': expected VX,VY,VZ (m/s)");
  return push;
}

}  // namespace

int main(int argc, char** argv) {
  // FILE (the first argument when it is not an option) and the repeatable --perturb are taken out
  // here; the shared command line reads the rest.
  std::string file = std::string(PARTRACE_MUJOCO_MODEL_DIR).empty() ? "" : std::string(PARTRACE_MUJOCO_MODEL_DIR) + "/humanoid/humanoid.xml";
  std::vector<std::string> perturbations;
  std::vector<char*> arguments{argv[0]};
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (i == 1 && !argument.empty() && argument[0] != '-') {
      file = argument;
    } else if (argument == "--perturb" && i + 1 < argc) {
      perturbations.push_back(argv[++i]);
    } else if (argument == "--list") {
      list = true;
    } else {
      arguments.push_back(argv[i]);
    }
  }
  io::Experiment experiment{"mjcf_particles", "Particle traces of an MJCF model: [FILE] --perturb NAME=DISTRIBUTION (repeatable), --list names"};
  experiment.defaults.particles = 40;
  experiment.defaults.duration = 2.0;
  experiment.defaults.out = "results/mjcf_particles";
  experiment.plots.telemetry_channel = "root_z";
  experiment.configuration["file"] = file;
  experiment.configuration["perturbations"] = perturbations;
  std::string perturb_file, keyframe, controller = "hold", push;
  double fall_height = -std::numeric_limits<double>::infinity(), stiffness = 200.0, damping = 10.0, control_period = 0.005, time_step = 0.0;
  try {
    const mjcf::ModelDescription description = mjcf::load_model(file);
    if (list) {
      const mjcf::Params names(description);
      for (const std::string& name : names.names()) std::cout << name << "\n";
      return 0;
    }
    std::cerr << description.report.to_string();
    const int status = io::run_experiment(
        static_cast<int>(arguments.size()), arguments.data(), experiment,
        [&](io::CommandLine& command_line) {
          std::string ignored;
          command_line.add_option("--perturb", "NAME=DIST", "perturb a named quantity (repeatable; --list shows the names)", &ignored);
          command_line.add_option("--perturb-file", "FILE", "NAME=DISTRIBUTION lines", &perturb_file);
          command_line.add_option("--keyframe", "NAME", "start from this keyframe (default: the file's pose)", &keyframe);
          command_line.add_option("--controller", "hold|zero", "PD hold of the start pose through the actuators, or none", &controller);
          command_line.add_option("--kp", "N*M/RAD", "hold controller stiffness", &stiffness);
          command_line.add_option("--kd", "N*M*S/RAD", "hold controller damping", &damping);
          command_line.add_option("--control-period", "SECONDS", "hold controller period", &control_period);
          command_line.add_option("--push", "VX,VY,VZ", "velocity added to the root at the start (m/s)", &push);
          command_line.add_option("--fall-height", "METRES", "a trace fails when the root is lower", &fall_height);
          command_line.add_option("--time-step", "SECONDS", "physics step (default: the file's option/timestep)", &time_step);
        },
        [&](const io::CommonOptions& options) {
          MjcfModel::Params nominal(description);
          if (!keyframe.empty()) nominal.task.keyframe = description.keyframe_index(keyframe);
          nominal.task.push = parse_push(push);
          nominal.task.fall_height = fall_height;
          if (controller != "hold" && controller != "zero") throw std::invalid_argument("--controller '" + controller + "': expected hold or zero");
          nominal.task.hold = controller == "hold";
          nominal.task.hold_stiffness = stiffness;
          nominal.task.hold_damping = damping;
          nominal.task.control_period = control_period;
          RuntimeFields uncertainty;
          for (const std::string& text : perturbations) bind_perturbation(uncertainty, text);
          if (!perturb_file.empty()) {
            std::ifstream in(perturb_file);
            if (!in) throw std::invalid_argument("--perturb-file '" + perturb_file + "' cannot be read");
            for (std::string line; std::getline(in, line);) {
              line = line.substr(0, line.find('#'));
              line.erase(0, line.find_first_not_of(" \t"));
              line.erase(line.find_last_not_of(" \t\r") + 1);
              if (!line.empty()) bind_perturbation(uncertainty, line);
            }
          }
          uncertainty.validate(nominal);
          ParticleOptions particle;
          particle.duration = options.duration;
          particle.time_step = time_step > 0.0 ? time_step : description.timestep;
          particle.nominal_first = true;
          return Ensemble<ImportedParticle>(ImportedParticle(uncertainty, nominal, particle), options.particles, options.seed);
        });
    return status;
  } catch (const std::exception& error) {
    std::cerr << "mjcf_particles: " << error.what() << "\n";
    return 2;
  }
}
