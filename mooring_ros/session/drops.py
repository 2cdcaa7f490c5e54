"""Inputs the node never saw: gaps in the publishers' sequence numbers.

ROS 2 headers carry no sequence number, but the middleware numbers every sample a publisher
writes (``publication_sequence_number`` of rclpy's message info; Fast DDS fills it). A sample
lost on the way (best effort) or overwritten in the subscription's queue before the node took it
(a full ``KEEP_LAST`` history: more inputs than the node can process) shows as a gap in those
numbers. The message info does not say which publisher a sample came from, so each number is
matched to the stream whose last number is the closest below it; with one publisher per topic
(the usual case) the count is exact, with several it is a good estimate.
"""
from __future__ import annotations


class SequenceGaps:
    def __init__(self, streams: int = 8):
        self.last: list[int] = []
        self.streams = streams
        self.lost = 0

    def seen(self, seq: int | None) -> int:
        """Note a sample's sequence number; returns how many were lost just before it."""
        if seq is None or seq <= 0:           # not provided by this middleware
            return 0
        below = [s for s in self.last if s < seq]
        if not below:                         # a new publisher (or the first sample)
            self.last.append(seq)
            if len(self.last) > self.streams:
                self.last.remove(min(self.last))
            return 0
        prev = max(below)
        self.last[self.last.index(prev)] = seq
        gap = seq - prev - 1
        self.lost += gap
        return gap
