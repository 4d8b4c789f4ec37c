// Pieces of a board's --stats and summary that more than one board reports the same way.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "output_fifo/display_path.h"
#include "output_fifo/output_fifo.h"
#include "video_decoder/frame_source.h"

namespace lensvp::platform {

// --stats: how the video input was decoded (input_ahead: frames decoded ahead, 0 when in the
// simulation thread or not a video; input_waits / input_wait_s: frames the simulation waited for).
void add_input_ahead_stats(nlohmann::json& j, const models::FrameSource& source);

// `output_fifo` of --stats: depth, max_fill, bram_blocks, width_bits, sync_clocks,
// backpressure_cycles, coupling ("lockstep" with clocks_per_pixel, or "fifo").  fifo: null in
// lock-step.
nlohmann::json output_fifo_json(const models::DisplayPath& path, const models::OutputFifo* fifo);

// The summary's line about the display path: lock-step N clocks a pixel, or the FIFO.
std::string display_path_line(const models::DisplayPath& path, const models::OutputFifo* fifo, double pixel_mhz);

// The summary's block RAMs of the output FIFO: "2", or "0 (distributed RAM)" (its slices are on
// the display path's line).
std::string fifo_blocks_phrase(const models::OutputFifo& fifo);

// The frame rate the display path sustains on its raster at this clock: frame_rate ×
// clock / required clock, at most frame_rate (below it whenever the clock is short of the
// required one); a run with underruns never reports the full frame_rate: if the required
// clock does not explain them (bank-port conflicts), output_fps is reported.
double sustainable_fps(double frame_rate, double clock_mhz, double required_mhz, std::uint64_t underruns,
                       double output_fps);
// The summary's "sustainable N fps" from --stats (sustainable_fps, dac_fps), saying why when it is
// below the display's rate: that display is not held at this clock (its frames underrun).
std::string sustainable_phrase(const nlohmann::json& j);

}  // namespace lensvp::platform
