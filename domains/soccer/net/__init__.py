"""The soccer server on the network: UDP for teams that speak rcssserver's protocol.

``gateway`` (remote clients as agents of the soccer world), ``udp`` (datagrams),
``monitor`` (the live monitor feed), ``live`` (a live game as a growing game log,
for ``mpades soccer view --live``), ``serve`` (``mpades soccer serve``) and
``client`` (``mpades soccer client``: our teams as UDP clients).
"""
