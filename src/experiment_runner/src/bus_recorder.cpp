#include "experiment_runner/bus_recorder.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <stdexcept>

#include "experiment_runner/mcap_writer.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/reader.hpp"
#include "herding_msgs/msgs.hpp"

namespace experiment_runner {

std::string ros_topic_name(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) return dds_topic.substr(2);
  return dds_topic.rfind("/", 0) == 0 ? dds_topic : "/" + dds_topic;
}

namespace {
std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}
}  // namespace

struct BusRecorder::Channel {
  virtual ~Channel() = default;
  virtual dds_entity_t reader() const = 0;
  virtual std::uint32_t matched() const = 0;
  std::uint16_t channel_id = 0;
};

namespace {
template <typename T>
struct TypedChannel : BusRecorder::Channel {
  TypedChannel(const herding_dds::Participant& p, const char* topic,
               herding_dds::QosProfile profile)
      : reader_(p, topic, profile, deep()) {}
  static herding_dds::QosOptions deep() {
    herding_dds::QosOptions o;
    o.depth = 256;  // the recorder must not lose samples the application keeps only 1 of
    return o;
  }
  dds_entity_t reader() const override { return reader_.handle(); }
  std::uint32_t matched() const override { return reader_.matched_writers(); }
  herding_dds::Reader<T> reader_;
};

struct TopicSpec {
  const char* topic;
  herding_dds::QosProfile profile;
  const dds_topic_descriptor_t* descriptor;
};
}  // namespace

BusRecorder::BusRecorder(const herding_dds::Participant& participant,
                         const std::string& mcap_path)
    : writer_(std::make_unique<McapWriter>(mcap_path)) {
  using herding_dds::QosProfile;
  namespace t = herding_msgs::topics;
  namespace m = herding_msgs;
  auto add = [&](std::unique_ptr<Channel> ch, const char* topic,
                 const dds_topic_descriptor_t* desc) {
    const std::string type_name = desc->m_typename;
    const std::string idl(herding_msgs::idl_schema(type_name));
    if (idl.empty()) throw std::logic_error("no omgidl schema for " + type_name);
    const auto schema = writer_->add_schema(type_name, "omgidl", idl);
    ch->channel_id =
        writer_->add_channel(schema, ros_topic_name(topic), "cdr", {{"dds_topic", topic}});
    channels_.push_back(std::move(ch));
  };
  add(std::make_unique<TypedChannel<m::WorldState>>(participant, t::kWorldState,
                                                    QosProfile::kState),
      t::kWorldState, herding_dds::TypeSupport<m::WorldState>::descriptor());
  add(std::make_unique<TypedChannel<m::VelocityCommand>>(participant, t::kVelocityCommand,
                                                         QosProfile::kCommands),
      t::kVelocityCommand, herding_dds::TypeSupport<m::VelocityCommand>::descriptor());
  add(std::make_unique<TypedChannel<m::ImmuneSignal>>(participant, t::kImmuneSignal,
                                                      QosProfile::kSignals),
      t::kImmuneSignal, herding_dds::TypeSupport<m::ImmuneSignal>::descriptor());
  add(std::make_unique<TypedChannel<m::ArenaInfo>>(participant, t::kArenaInfo,
                                                   QosProfile::kLatched),
      t::kArenaInfo, herding_dds::TypeSupport<m::ArenaInfo>::descriptor());
  add(std::make_unique<TypedChannel<m::Clock>>(participant, t::kClock, QosProfile::kState),
      t::kClock, herding_dds::TypeSupport<m::Clock>::descriptor());
  add(std::make_unique<TypedChannel<m::EpisodeEvent>>(participant, t::kEpisodeEvent,
                                                      QosProfile::kEvents),
      t::kEpisodeEvent, herding_dds::TypeSupport<m::EpisodeEvent>::descriptor());
  add(std::make_unique<TypedChannel<m::WorldControl>>(participant, t::kWorldControl,
                                                      QosProfile::kEvents),
      t::kWorldControl, herding_dds::TypeSupport<m::WorldControl>::descriptor());

  waitset_ = dds_create_waitset(participant.handle());
  herding_dds::check(waitset_, "dds_create_waitset");
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const dds_entity_t cond = dds_create_readcondition(channels_[i]->reader(), DDS_ANY_STATE);
    herding_dds::check(cond, "dds_create_readcondition");
    herding_dds::check(dds_waitset_attach(waitset_, cond, static_cast<dds_attach_t>(i)),
                       "dds_waitset_attach");
  }
  thread_ = std::thread([this] { run(); });
}

BusRecorder::~BusRecorder() {
  try {
    stop();
  } catch (...) {
  }
}

void BusRecorder::run() {
  auto last_flush = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    std::vector<dds_attach_t> triggered(channels_.size());
    const dds_return_t n = dds_waitset_wait(waitset_, triggered.data(), triggered.size(),
                                            DDS_MSECS(50));
    if (n < 0) break;  // waitset deleted
    if (n > 0) drain();
    // A killed run keeps everything up to the last flush: flush at least twice a second.
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush > std::chrono::milliseconds(500)) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (writer_) writer_->flush();
      last_flush = now;
    }
  }
}

void BusRecorder::drain() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!writer_) return;
  constexpr uint32_t kBatch = 64;
  for (auto& ch : channels_) {
    for (;;) {
      struct ddsi_serdata* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_takecdr(ch->reader(), samples, kBatch, infos, DDS_ANY_STATE);
      if (n <= 0) break;
      const std::uint64_t now = wall_ns();
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data && samples[i]) {
          const uint32_t size = ddsi_serdata_size(samples[i]);
          std::vector<std::uint8_t> bytes(size);
          ddsi_serdata_to_ser(samples[i], 0, size, bytes.data());
          const auto publish = infos[i].source_timestamp > 0
                                   ? static_cast<std::uint64_t>(infos[i].source_timestamp)
                                   : now;
          writer_->write_message(ch->channel_id, now, publish, bytes.data(), bytes.size());
          ++stats_.messages;
          stats_.bytes += size;
        }
        if (samples[i]) ddsi_serdata_unref(samples[i]);
      }
      if (static_cast<uint32_t>(n) < kBatch) break;
    }
  }
}

void BusRecorder::stop() {
  if (stop_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
  drain();
  std::lock_guard<std::mutex> lock(mutex_);
  if (waitset_ > 0) dds_delete(waitset_);
  waitset_ = 0;
  if (writer_) writer_->close();
  writer_.reset();
}

std::uint32_t BusRecorder::matched_writers() const {
  std::uint32_t total = 0;
  for (const auto& ch : channels_) total += ch->matched();
  return total;
}

RecorderStats BusRecorder::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace experiment_runner
