// ShoulderLab's solver worker: a Web Worker with its own instance of the module
// (src/app/solver_worker.rs; the page starts it, src/app/platform/web.rs). web/build.sh copies
// it into pkg/, beside shoulderlab.js.
//
// Messages in: {module} once (the page's compiled WebAssembly.Module, instantiated here without
// fetching or compiling again), then {job} (a Uint8Array, src/app/wire.rs) for each request.
// Out: {started: true} as soon as the module arrives (the page waits for it before it sets up
// the GPU: until its thread has a moment, the messages it posted wait there, the first job
// among them), {progress: Uint32Array [frames solved, frames to solve]} while a job is solved,
// {reply: Uint8Array} when it is done, {failed: message} if the module cannot run here (the
// page then solves on its own thread).
//
// The job in flight is solved in slices of about 12 ms; between slices this worker reads its
// messages, so a newer job replaces the one in flight after its current slice. A message
// channel, not setTimeout, schedules the next slice (no 4 ms clamp between slices).
import init, { SolverService } from "./shoulderlab.js";

let service = null;
let job = null;
let scheduled = false;
let lastProgress = "";
const tick = new MessageChannel();

function schedule() {
  if (!scheduled && service) {
    scheduled = true;
    tick.port2.postMessage(null);
  }
}

tick.port1.onmessage = () => {
  scheduled = false;
  try {
    if (job !== null) {
      service.submit(job);
      job = null;
    }
    const reply = service.step();
    if (reply !== undefined) {
      lastProgress = "";
      self.postMessage({ reply }, [reply.buffer]);
    } else {
      const progress = Uint32Array.from(service.progress());
      const key = progress.join(",");
      if (key !== lastProgress) {
        lastProgress = key;
        self.postMessage({ progress });
      }
    }
    if (service.busy() || job !== null) schedule();
  } catch (e) {
    service = null;
    self.postMessage({ failed: "the solver worker failed: " + (e && e.message ? e.message : e) });
  }
};

self.onmessage = async (e) => {
  const m = e.data;
  if (m.module !== undefined) {
    self.postMessage({ started: true });
    try {
      await init({ module_or_path: m.module });
      service = new SolverService();
      schedule();
    } catch (err) {
      self.postMessage({ failed: "the module did not start in the solver worker: " + (err && err.message ? err.message : err) });
    }
    return;
  }
  if (m.job !== undefined) {
    // Only the newest job matters.
    job = m.job;
    schedule();
  }
};
