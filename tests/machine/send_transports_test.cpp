// One job over Modbus TCP, Modbus RTU (socat pty pair) and the serial line protocol
// (socat pty pair): the real `cloudrp send` against the real `cloudrp sim`; the sim's
// build log equals the job layer by layer (index, z, thickness, loops, vertices).
#include <gtest/gtest.h>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

void send_over(const std::string& server_uri, const std::string& client_uri, TempDir& d) {
  const LayerStack job = write_job(variable_job(30), d.path / "job.cli");
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), server_uri, d.path / "machine", 5);
  ASSERT_TRUE(sim.ready()) << sim.err();
  const auto r = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile",
                              shipped_profile("sim-variable"), "--connect", client_uri,
                              "--state-dir", (d.path / "state").string()},
                             d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err << "\nsim: " << sim.err();
  EXPECT_NE(r.out.find("done: 30 layers sent"), std::string::npos) << r.out;
  EXPECT_TRUE(log_equals(read_build_log(d.path / "machine" / "build-log.jsonl"), job));
}

}  // namespace

TEST(SendTransports, ModbusTcp) {
  TempDir d("send-tcp");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  send_over(uri, uri, d);
}

TEST(SendTransports, ModbusRtuOverPtyPair) {
  TempDir d("send-rtu");
  PtyPair pty(d.path, "rtu");
  ASSERT_TRUE(pty.ready());
  send_over("rtu://" + pty.a() + "?baud=115200&parity=N&slave=1",
            "rtu://" + pty.b() + "?baud=115200&parity=N&slave=1", d);
}

TEST(SendTransports, SerialLineOverPtyPair) {
  TempDir d("send-serial");
  PtyPair pty(d.path, "serial");
  ASSERT_TRUE(pty.ready());
  send_over("serial://" + pty.a() + "?baud=115200",
            "serial://" + pty.b() + "?baud=115200", d);
}

TEST(SendTransports, DryRunNeedsNoMachine) {
  TempDir d("send-dry");
  write_job(variable_job(12), d.path / "job.cli");
  const auto r = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile",
                              shipped_profile("sim-variable"), "--dry-run"},
                             d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("plan: "), std::string::npos);
  EXPECT_NE(r.out.find("done: 12 layers sent to inproc://"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d.path / "job.cli.state"));  // a dry run leaves no journal behind
}
