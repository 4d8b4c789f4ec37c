// lensvp calibrate IMAGES... --board 9x6 | --opencv FILE.yaml [--compare [FRAMES...]]:
// from a camera to a configuration file the platform and the firmware take.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calib/camera.h"
#include "calib/compare.h"
#include "calib/config_file.h"
#include "calib/fit.h"
#include "cli/calib_options.h"
#include "cli/checked_options.h"
#include "cli/commands.h"
#include "cli/outputs.h"
#include "fileio/safe_file.h"
#include "cli/image_io.h"
#include "resampler_core/mesh.h"

namespace lensvp::cli {

namespace {

struct CalibrateOptions {
  std::vector<std::string> images;
  std::string board = "9x6", norm = "corner", config, fw_header, opencv, mesh_out;
  bool fit_centre = false, image_centre = false, json = false, force = false, compare = false;
};

// The chessboard search's cost grows with the image: photos larger than this are refused.
constexpr double kMaxCalibPixels = 25e6;

std::string size_str(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

nlohmann::json firmware_values(const core::CorrectionConfig& cfg) { return calib::config_json(cfg)["firmware"]; }

// --mesh-out: the same correction as the fine resampler's displacement mesh (64 px squares),
// from the full camera model when there is one, else from the one-parameter k (built, not
// written: `m` is written with the other outputs).
nlohmann::json make_mesh_out(const std::string& path, const core::CorrectionConfig& cfg, const calib::CameraModel* cam,
                             resampler::DisplacementMesh& m) {
  resampler::MeshError err;
  try {
    if (cam) {
      m = resampler::mesh_from_camera(cam->camera_matrix, cam->dist_coeffs, cam->size);
      err = resampler::mesh_error(m, resampler::exact_camera_map(cam->camera_matrix, cam->dist_coeffs, cam->size));
    } else {
      m = resampler::mesh_from_barrel(cfg);
      err = resampler::mesh_error(m, resampler::exact_barrel_map(cfg, cfg.width, cfg.height));
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--mesh-out: the correction does not fit the resampler's mesh: ") + e.what());
  }
  return {{"file", path},          {"model", cam ? "opencv" : "one-parameter"},
          {"width", m.width},      {"height", m.height},
          {"square", m.square},    {"cols", m.cols},
          {"rows", m.rows},        {"worst_px", err.worst_px},
          {"rms_px", err.rms_px},  {"max_abs_dx_px", err.max_abs_dx},
          {"max_abs_dy_px", err.max_abs_dy}};
}

// Every output and input path, checked before any work (cli/outputs.h): none missing its
// directory, none overwritten without --force, no two naming the same file.
void check_outputs(const CalibrateOptions& o, const CLI::App& cmd) {
  OutputPaths out(o.force);
  for (const auto& image : o.images) out.input("IMAGES", image);
  if (cmd.get_option("--opencv")->count()) out.input("--opencv", o.opencv);
  if (cmd.get_option("--config")->count()) out.file("--config", o.config);
  if (cmd.get_option("--fw-header")->count()) out.file("--fw-header", o.fw_header);
  if (cmd.get_option("--mesh-out")->count()) out.file("--mesh-out", o.mesh_out);
}

// --config / --fw-header / --mesh-out, once the correction is known: all made first, then
// written (each whole or not at all).
void write_outputs(const CalibrateOptions& o, const core::CorrectionConfig& cfg, const nlohmann::json& provenance,
                   nlohmann::json& j, const calib::CameraModel* cam = nullptr) {
  resampler::DisplacementMesh mesh;
  nlohmann::json mesh_j;
  if (!o.mesh_out.empty()) mesh_j = make_mesh_out(o.mesh_out, cfg, cam, mesh);
  const std::string config = o.config.empty() ? "" : calib::config_json(cfg, provenance).dump(2) + "\n";
  const std::string from = provenance.contains("images") ? "fitted to the chessboard images " + provenance["images"].dump()
                                                         : "from " + provenance.value("source", std::string());
  const std::string header = o.fw_header.empty() ? "" : calib::firmware_header(cfg, from);
  // All written to temporary files and checked, then renamed: one that fails leaves none.
  std::vector<std::unique_ptr<fileio::OutputFile>> files;
  try {
    const auto put = [&files](const std::string& path, const std::string& text) {
      files.push_back(std::make_unique<fileio::OutputFile>(path));
      files.back()->stream() << text;
    };
    if (!o.mesh_out.empty()) put(o.mesh_out, resampler::mesh_file_text(mesh)), j["mesh"] = mesh_j;
    if (!o.config.empty()) put(o.config, config), j["config"] = o.config;
    if (!o.fw_header.empty()) put(o.fw_header, header), j["fw_header"] = o.fw_header;
    for (auto& f : files) f->finish();
    for (auto& f : files) f->commit();
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

void print_outputs(const nlohmann::json& j) {
  if (j.contains("mesh")) {
    const auto& m = j["mesh"];
    std::cout << std::fixed << std::setprecision(3) << "  mesh (" << m["model"].get<std::string>() << " model, "
              << m["cols"].get<int>() << "x" << m["rows"].get<int>() << " squares of " << m["square"].get<int>()
              << " px) written to " << m["file"].get<std::string>() << ": worst " << m["worst_px"].get<double>()
              << " px, RMS " << m["rms_px"].get<double>() << " px from the exact mapping; |dx| <= "
              << m["max_abs_dx_px"].get<double>() << ", |dy| <= " << m["max_abs_dy_px"].get<double>() << " px\n";
  }
  if (j.contains("config")) std::cout << "  config written to " << j["config"].get<std::string>() << "\n";
  if (j.contains("fw_header")) std::cout << "  firmware header written to " << j["fw_header"].get<std::string>() << "\n";
}

void put_straightness(nlohmann::json& j, const calib::Straightness& before, const calib::Straightness& after) {
  j["rms_before_px"] = before.rms_px;
  j["worst_before_px"] = before.worst_px;
  j["rms_after_px"] = after.rms_px;
  j["worst_after_px"] = after.worst_px;
}

std::string px(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v << " px";
  return s.str();
}

void print_result(const nlohmann::json& j, const std::string& centre_how) {
  std::cout << std::setprecision(6) << std::fixed << "  k = " << j["k"].get<double>() << " (" << j["norm"].get<std::string>()
            << " normalisation; Q16.16 " << j["firmware"]["k_q16"].get<std::uint32_t>() << "), centre "
            << std::setprecision(1) << j["centre"][0].get<double>() << "," << j["centre"][1].get<double>() << " ("
            << centre_how << ")\n";
}

int calibrate_images(const CalibrateOptions& o) {
  if (o.images.empty()) throw UsageError("give chessboard IMAGES (or --opencv FILE)");
  if (o.compare) throw UsageError("--compare needs --opencv FILE (it compares with OpenCV's full model)");
  const calib::BoardSize board = board_option(o.board);
  std::vector<std::vector<cv::Point2d>> views;
  nlohmann::json used = nlohmann::json::array(), skipped = nlohmann::json::array();
  cv::Size size;
  std::string first;
  for (const auto& path : o.images) {
    const cv::Mat img = read_image(path);
    if (img.cols > core::kMaxDimension || img.rows > core::kMaxDimension || double(img.cols) * img.rows > kMaxCalibPixels)
      throw UsageError("'" + path + "' is " + size_str(img.cols, img.rows) + ": calibrate takes images up to " +
                       std::to_string(core::kMaxDimension) + " px a side and " + std::to_string(int(kMaxCalibPixels / 1e6)) +
                       " Mpixel (a 6000x4000 photo)");
    if (first.empty()) {
      first = path;
      size = img.size();
    } else if (img.size() != size) {
      throw UsageError("'" + path + "' is " + size_str(img.cols, img.rows) + ", '" + first + "' is " +
                       size_str(size.width, size.height) + ": all images must come from one camera at one size");
    }
    const calib::CornerSearch s = calib::find_corners(img, board);
    if (s.found) {
      views.push_back(s.corners);
      used.push_back(path);
      continue;
    }
    const std::string reason = s.other_size ? "shows a " + s.other_size->str() + " chessboard, not " + board.str() +
                                                  " (pass --board " + s.other_size->str() + ")"
                                            : "no " + board.str() + " chessboard found";
    skipped.push_back({{"image", path}, {"reason", reason}});
    std::cerr << "lensvp calibrate: warning: '" << path << "': " << reason << "; skipped\n";
  }
  if (views.empty()) {
    std::string why;
    for (const auto& s : skipped) why += (why.empty() ? "" : "; ") + s["image"].get<std::string>() + ": " + s["reason"].get<std::string>();
    throw UsageError("no " + board.str() + " chessboard in any of the " + std::to_string(o.images.size()) + " images (" + why + ")");
  }
  // The centre of distortion: fitted by default when the photos constrain it (both standard
  // errors under calib::kCentreConstrainedPx), else the image centre, saying so.
  if (o.fit_centre && o.image_centre) throw UsageError("--fit-centre and --image-centre exclude each other");
  const core::Normalisation norm = core::normalisation_from_string(o.norm);
  calib::FitResult fit;
  std::string centre_how, centre_note;
  bool centre_fitted = false;
  try {
    if (!o.image_centre) {
      try {
        fit = calib::fit_barrel(views, board, size, norm, true);
        centre_fitted = o.fit_centre || (fit.centre_sigma_px.x < calib::kCentreConstrainedPx &&
                                         fit.centre_sigma_px.y < calib::kCentreConstrainedPx);
      } catch (const std::invalid_argument& e) {
        if (o.fit_centre) throw;
        centre_note = e.what();
      }
    }
    if (!centre_fitted) {
      const calib::FitResult with_centre = fit;
      const bool tried = !o.image_centre && centre_note.empty();
      fit = calib::fit_barrel(views, board, size, norm, false);
      fit.centre_sigma_px = with_centre.centre_sigma_px;
      if (tried) {
        std::ostringstream m;
        m << std::setprecision(2) << std::fixed << "the photos do not constrain the centre of distortion (standard error "
          << fit.centre_sigma_px.x << "," << fit.centre_sigma_px.y << " px; fitted when both are under "
          << calib::kCentreConstrainedPx << "): the image centre is used; --fit-centre fits it anyway";
        centre_note = m.str();
      } else if (!centre_note.empty()) {
        centre_note = "the centre could not be fitted (" + centre_note + "): the image centre is used";
      }
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (centre_fitted) {
    std::ostringstream m;
    m << std::setprecision(2) << std::fixed << "fitted, to half pixels; standard error " << fit.centre_sigma_px.x << ","
      << fit.centre_sigma_px.y << " px";
    centre_how = m.str();
  } else {
    centre_how = o.image_centre ? "image centre, --image-centre" : "image centre";
  }
  if (!centre_note.empty()) std::cerr << "lensvp calibrate: note: " << centre_note << "\n";
  nlohmann::json j;
  j["source"] = "chessboard";
  j["k"] = fit.cfg.k;
  j["centre"] = {fit.cfg.centre_x < 0 ? (size.width - 1) / 2.0 : fit.cfg.centre_x,
                 fit.cfg.centre_y < 0 ? (size.height - 1) / 2.0 : fit.cfg.centre_y};
  j["centre_fitted"] = centre_fitted;
  j["centre_mode"] = o.fit_centre ? "fit" : o.image_centre ? "image" : "auto";
  j["centre_sigma_px"] = std::isfinite(fit.centre_sigma_px.x) && std::isfinite(fit.centre_sigma_px.y)
                             ? nlohmann::json::array({fit.centre_sigma_px.x, fit.centre_sigma_px.y})
                             : nlohmann::json();
  if (!centre_note.empty()) j["centre_note"] = centre_note;
  j["norm"] = o.norm;
  j["width"] = size.width;
  j["height"] = size.height;
  j["board"] = board.str();
  j["images_used"] = views.size();
  j["images_skipped"] = skipped.size();
  j["used"] = used;
  j["skipped"] = skipped;
  put_straightness(j, fit.before, fit.after);
  j["lm_evaluations"] = fit.evaluations;
  j["firmware"] = firmware_values(fit.cfg);
  nlohmann::json provenance{{"source", "chessboard"}, {"images", used}, {"board", board.str()},
                            {"rms_before_px", fit.before.rms_px}, {"rms_after_px", fit.after.rms_px}};
  write_outputs(o, fit.cfg, provenance, j);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "calibrated from " << views.size() << " of " << o.images.size() << " images (" << size_str(size.width, size.height)
            << ", " << board.str() << " board, one k for all)\n";
  print_result(j, centre_how);
  if (!centre_note.empty()) std::cout << "  note: " << centre_note << "\n";
  std::cout << "  straightness (corner distance from the rows' and columns' lines): before RMS " << px(fit.before.rms_px)
            << ", worst " << px(fit.before.worst_px) << "; after RMS " << px(fit.after.rms_px) << ", worst "
            << px(fit.after.worst_px) << "\n";
  for (const auto& s : skipped)
    std::cout << "  skipped " << s["image"].get<std::string>() << ": " << s["reason"].get<std::string>() << "\n";
  print_outputs(j);
  return 0;
}

std::string straight_str(const std::optional<calib::Straightness>& s) {
  if (!s) return "no board found";
  return "RMS " + px(s->rms_px) + ", worst " + px(s->worst_px);
}

nlohmann::json comparison_json(const calib::UndistortComparison& c, calib::BoardSize board) {
  nlohmann::json j;
  j["ground_truth"] = c.ground_truth;
  if (c.ground_truth) {
    j["psnr_core_db"] = c.psnr_core_db;
    j["psnr_opencv_db"] = c.psnr_opencv_db;
  }
  j["psnr_core_vs_opencv_db"] = c.psnr_core_vs_opencv_db;
  j["straightness"] = {{"camera", straightness_json(c.frame_straightness, board)},
                       {"core", straightness_json(c.core_straightness, board)},
                       {"opencv", straightness_json(c.opencv_straightness, board)}};
  return j;
}

int calibrate_opencv(const CalibrateOptions& o) {
  if (!o.images.empty() && !o.compare)
    throw UsageError("IMAGES and --opencv exclude each other (with --compare, IMAGES are frames to compare)");
  const calib::BoardSize board = board_option(o.board);
  calib::CameraModel cam;
  calib::CameraFit fit;
  try {
    cam = calib::read_camera(o.opencv);
    fit = calib::fit_camera(cam, core::normalisation_from_string(o.norm), o.fit_centre);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // The virtual board: what the camera sees of it, and that corrected by the core with k.
  const calib::UndistortComparison virt = calib::compare_undistortion(cam, fit.cfg, board);
  nlohmann::json j;
  j["source"] = "opencv";
  j["opencv_file"] = o.opencv;
  j["distortion_coefficients"] = int(cam.dist_coeffs.total());
  j["k"] = fit.cfg.k;
  j["centre"] = {fit.cfg.centre_x, fit.cfg.centre_y};
  j["centre_fitted"] = o.fit_centre;
  j["norm"] = o.norm;
  j["width"] = cam.size.width;
  j["height"] = cam.size.height;
  j["images_used"] = 0;
  j["loss_rms_px"] = fit.rms_px;
  j["loss_worst_px"] = fit.worst_px;
  j["loss_samples"] = fit.samples;
  j["board"] = board.str();
  if (virt.frame_straightness && virt.core_straightness) put_straightness(j, *virt.frame_straightness, *virt.core_straightness);
  j["firmware"] = firmware_values(fit.cfg);
  if (o.compare) {
    nlohmann::json cmp = nlohmann::json::array();
    if (o.images.empty()) cmp.push_back(comparison_json(virt, board));
    for (const auto& path : o.images) {
      try {
        cmp.push_back(comparison_json(calib::compare_undistortion(cam, fit.cfg, board, read_image(path)), board));
      } catch (const std::invalid_argument& e) {
        throw UsageError("'" + path + "': " + e.what());
      }
      cmp.back()["frame"] = path;
    }
    j["compare"] = cmp;
  }
  write_outputs(o, fit.cfg, {{"source", "opencv " + o.opencv}, {"loss_rms_px", fit.rms_px}, {"loss_worst_px", fit.worst_px}}, j,
                &cam);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "converted " << o.opencv << " (" << size_str(cam.size.width, cam.size.height) << ", " << cam.dist_coeffs.total()
            << " distortion coefficients) to the one-parameter model\n";
  print_result(j, o.fit_centre ? "fitted, to half pixels" : "principal point, to half pixels");
  std::cout << "  loss against the full model (input pixel the core reads vs OpenCV's, " << fit.samples
            << " grid points): RMS " << px(fit.rms_px) << ", worst " << px(fit.worst_px) << "\n"
            << "  virtual " << board.str() << " board: straightness as seen " << straight_str(virt.frame_straightness)
            << "; corrected by the core " << straight_str(virt.core_straightness) << "\n";
  if (j.contains("compare"))
    for (const auto& c : j["compare"]) {
      std::cout << "  compare on " << c.value("frame", std::string("the virtual board (ground truth: the undistorted board)"))
                << ":\n" << std::fixed << std::setprecision(2);
      if (c["ground_truth"].get<bool>())
        std::cout << "    PSNR vs ground truth: core (one k) " << c["psnr_core_db"].get<double>() << " dB, cv::undistort (full model) "
                  << c["psnr_opencv_db"].get<double>() << " dB\n";
      std::cout << "    PSNR core vs cv::undistort: " << c["psnr_core_vs_opencv_db"].get<double>() << " dB\n";
      for (const char* who : {"camera", "core", "opencv"}) {
        const auto& s = c["straightness"][who];
        std::cout << "    straightness " << std::left << std::setw(7) << who << std::right
                  << (s["found"].get<bool>() ? "RMS " + px(s["rms_px"].get<double>()) + ", worst " + px(s["worst_px"].get<double>())
                                             : std::string("no board found"))
                  << "\n";
      }
    }
  print_outputs(j);
  return 0;
}

}  // namespace

Runner add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "fit k (and the centre) to chessboard photos or an OpenCV calibration");
  auto o = std::make_shared<CalibrateOptions>();
  cmd->add_option("IMAGES", o->images, "chessboard photos from one camera (with --opencv --compare: frames to compare)");
  cmd->add_option("--board", o->board, "inner corners per row x per column, as OpenCV counts them")->capture_default_str();
  cmd->add_flag("--fit-centre", o->fit_centre,
                "fit the centre of distortion even when the photos hardly constrain it (default with photos: fitted "
                "when they constrain it, else the image centre; with --opencv: the principal point)");
  cmd->add_flag("--image-centre", o->image_centre, "photos: keep the centre of distortion at the image centre");
  cmd->add_option("--norm", o->norm, "normalisation of k, as for correct: corner | edge")
      ->check(one_of({"corner", "edge"}))->capture_default_str();
  cmd->add_option("--config", o->config, "write the configuration file (read by correct/run --config)");
  cmd->add_option("--fw-header", o->fw_header, "write a C header with a lensvp_fw_config initializer");
  cmd->add_option("--mesh-out", o->mesh_out, "write the correction as the fine resampler's displacement mesh (full model with --opencv)");
  cmd->add_option("--opencv", o->opencv, "OpenCV calibration (cv::FileStorage YAML) to convert instead of IMAGES");
  cmd->add_flag("--compare", o->compare, "with --opencv: the core's correction vs cv::undistort, PSNR and straightness");
  cmd->add_flag("--json", o->json, "print the figures as one JSON object");
  cmd->add_flag("--force", o->force, "overwrite existing --config / --fw-header / --mesh-out files");
  return [o, cmd] {
    check_outputs(*o, *cmd);
    return o->opencv.empty() ? calibrate_images(*o) : calibrate_opencv(*o);
  };
}

}  // namespace lensvp::cli
