"""A run as Foxglove sees it: the world, the robot and its map, and the mission's state, as
messages in Foxglove's own schemas on named channels.

The builders here are pure: a picture of the world or an event in, messages out. A
:class:`~core.foxglove.publisher.SessionPublisher` subscribes to a run's events and logs the
messages on the channels of a Foxglove context; whatever sinks that context has (an MCAP
file, a live WebSocket server) receive them. Opening those sinks is the caller's business.
"""
