//! A run streamed to a watching viewer: a loopback gRPC server of Rerun's
//! message proxy (the protocol `--connect` speaks) stands in for the viewer
//! and sees the clearance series arrive in batches while the run goes, not
//! in one piece at its end (issue 13: live plots when streaming).

use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use re_protos::log_msg::v1alpha1::log_msg::Msg;
use re_protos::sdk_comms::v1alpha1::message_proxy_service_server::{
    MessageProxyService, MessageProxyServiceServer,
};
use re_protos::sdk_comms::v1alpha1::{
    ReadMessagesRequest, ReadMessagesResponse, ReadTablesRequest, ReadTablesResponse,
    WriteMessagesRequest, WriteMessagesResponse, WriteTableRequest, WriteTableResponse,
};
use rerun::external::re_log_encoding::ToApplication as _;
use rerun::log::Chunk;

/// Receives messages; for each chunk of the smallest clearance it sends the
/// chunk's latest `sim_time` (s) to the test.
struct Viewer {
    clearance: mpsc::Sender<f64>,
}

type Nothing<T> = tonic::codegen::tokio_stream::Empty<Result<T, tonic::Status>>;

#[tonic::async_trait]
impl MessageProxyService for Viewer {
    async fn write_messages(
        &self,
        request: tonic::Request<tonic::Streaming<WriteMessagesRequest>>,
    ) -> Result<tonic::Response<WriteMessagesResponse>, tonic::Status> {
        let mut messages = request.into_inner();
        while let Some(message) = messages.message().await? {
            let Some(Msg::ArrowMsg(arrow)) = message.log_msg.and_then(|m| m.msg) else {
                continue;
            };
            let arrow = arrow
                .to_application(())
                .map_err(|e| tonic::Status::invalid_argument(e.to_string()))?;
            let chunk = Chunk::from_arrow_msg(&arrow)
                .map_err(|e| tonic::Status::invalid_argument(e.to_string()))?;
            if chunk.entity_path().to_string() != "/plots/clearance/min" {
                continue;
            }
            if let Some(t) = chunk
                .timelines()
                .get(&"sim_time".into())
                .and_then(|t| t.times_raw().iter().max().copied())
            {
                self.clearance.send(t as f64 * 1e-9).ok();
            }
        }
        Ok(tonic::Response::new(WriteMessagesResponse {}))
    }

    type ReadMessagesStream = Nothing<ReadMessagesResponse>;
    async fn read_messages(
        &self,
        _: tonic::Request<ReadMessagesRequest>,
    ) -> Result<tonic::Response<Self::ReadMessagesStream>, tonic::Status> {
        Err(tonic::Status::unimplemented("this viewer only receives"))
    }

    async fn write_table(
        &self,
        _: tonic::Request<WriteTableRequest>,
    ) -> Result<tonic::Response<WriteTableResponse>, tonic::Status> {
        Err(tonic::Status::unimplemented("this viewer only receives"))
    }

    type ReadTablesStream = Nothing<ReadTablesResponse>;
    async fn read_tables(
        &self,
        _: tonic::Request<ReadTablesRequest>,
    ) -> Result<tonic::Response<Self::ReadTablesStream>, tonic::Status> {
        Err(tonic::Status::unimplemented("this viewer only receives"))
    }
}

#[test]
fn a_watching_viewer_sees_the_clearance_while_the_run_goes() {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .expect("a tokio runtime");
    let listener = runtime
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .expect("a loopback port");
    let port = listener.local_addr().expect("its address").port();
    let (clearance, arrivals) = mpsc::channel();
    runtime.spawn(tonic::transport::Server::builder().serve_with_incoming(
        MessageProxyServiceServer::new(Viewer { clearance }),
        tokio_stream::wrappers::TcpListenerStream::new(listener),
    ));

    // 20 s of crossing paced at ten times real time: about 2 s of wall time,
    // the series going out every 0.5 s of simulated time.
    let duration = 20.0;
    let mut run = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["scene", "crossing", "--duration", "20", "--realtime", "10"])
        .args(["--quiet", "--connect"])
        .arg(format!("rerun+http://127.0.0.1:{port}/proxy"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("gtvp runs");
    // The latest sim_time of each clearance batch that arrived while the
    // run was still going.
    let mut during = Vec::new();
    loop {
        let running = run.try_wait().expect("the run's status").is_none();
        match arrivals.recv_timeout(Duration::from_millis(20)) {
            Ok(t) if running => during.push(t),
            Ok(_) => {}
            Err(_) if running => {}
            Err(_) => break,
        }
    }
    let out = run.wait_with_output().expect("the run ends");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        during.len() >= 10,
        "{} clearance batches arrived during the run: {during:?}",
        during.len()
    );
    assert!(
        during[0] < duration / 4.0,
        "the first batch reached t = {} s of a {duration} s run",
        during[0]
    );
    assert!(
        during.windows(2).all(|w| w[0] <= w[1]),
        "batches in time order: {during:?}"
    );
}
