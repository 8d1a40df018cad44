# smbc::io: the outside world's ends of the loop: frame sources (video files, V4L2 cameras,
# GStreamer pipelines, through OpenCV's video I/O) and command sinks and receivers (CSV, JSON lines,
# UDP, serial over termios, MQTT over libmosquitto). Depends on core only: the commands it carries
# are plain values, so the simulator's stand-in table (apps) can receive them without vision.
smbc_add_module(io PUBLIC smbc::core opencv_core
                PRIVATE opencv_videoio nlohmann_json::nlohmann_json fmt::fmt mosquitto Threads::Threads)
