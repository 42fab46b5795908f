#!/usr/bin/python3
"""A client not written in this project's C++: the official Python gRPC (Debian python3-grpcio)
with message classes from `protoc --python_out`, driving gaia-server.

  python_client.py GENERATED_DIR HOST:PORT  →  prints "<id> <frames> <first frame is a JPEG>"
"""

import sys

import grpc

sys.path.insert(0, sys.argv[1])
from gaia.v1 import avatar_pb2 as pb  # noqa: E402

SERVICE = "/gaia.v1.AvatarService/"


def main():
    channel = grpc.insecure_channel(sys.argv[2])
    create = channel.unary_unary(SERVICE + "CreateIdentity",
                                 request_serializer=pb.CreateIdentityRequest.SerializeToString,
                                 response_deserializer=pb.Identity.FromString)
    identity = create(pb.CreateIdentityRequest(spec=pb.IdentitySpec(seed=3, shape=[0.5])), timeout=60)
    animate = channel.stream_stream(SERVICE + "Animate",
                                    request_serializer=pb.AnimateRequest.SerializeToString,
                                    response_deserializer=pb.AnimateResponse.FromString)

    def requests():
        yield pb.AnimateRequest(config=pb.StreamConfig(
            identity_id=identity.id, output=pb.OutputConfig(format=pb.JPEG, width=64), policy=pb.LOSSLESS))
        for i in range(4):
            yield pb.AnimateRequest(frame=pb.FlameFrame(sequence=i, expr=[0.0, 0.3 * i], jaw_pose=[0.05 * i, 0, 0]))
        yield pb.AnimateRequest(end=pb.EndOfStream())

    frames = [r.frame for r in animate(requests(), metadata=[("x-avatar-id", identity.id)], timeout=60)
              if r.HasField("frame")]
    print(identity.id, len(frames), frames[0].payload[:2] == b"\xff\xd8")


if __name__ == "__main__":
    main()
